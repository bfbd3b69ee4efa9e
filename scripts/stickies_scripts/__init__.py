"""The Python side of scripts/: the real-time runs (faults, soak, bench-loop,
reliability) and what they share, each written once:

  procs        /proc scanning (children, argv, CPU ticks, RSS, fds)
  lcmlog       LCM event logs (lcm-logger's format) read with struct
  lcmtypes     the generated `stickies` message types, without `import lcm`
  frames       stickies-analyze's frames.csv
  instance     run.instance: the ports and shm names of a run, from stickies-config
  supervision  supervisor_t messages as a time series of states
  fault_eval   what a fault did: detection, restart, resume, misaligned frames
  soak_eval    the soak's survival, growth and log-completeness figures

Standard library only (matplotlib where a figure is drawn), for Debian's
/usr/bin/python3; the entry points are the bash scripts beside this folder.
"""
