# A layer over configs/sim.yaml with one bad value: the error must name this
# file, not sim.yaml (ecosystem.config_layers_error_names_the_layer).
controller:
  kd: fast
