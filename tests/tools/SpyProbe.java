// A Java agent for the lcm-spy test (tests/tools/lcm_spy_xvfb.sh): loaded
// with JAVA_TOOL_OPTIONS=-javaagent:spy_probe.jar=OUTFILE, it waits for
// Spy's window and then, twice a second, writes the rows of its channel
// table (channel, type, ...) to OUTFILE, one tab-separated line per row, so
// the test can check which of our types Spy decoded.
import java.awt.Component;
import java.awt.Container;
import java.awt.Frame;
import java.io.FileOutputStream;
import java.io.PrintStream;
import java.lang.instrument.Instrumentation;
import java.nio.charset.StandardCharsets;
import javax.swing.JTable;
import javax.swing.SwingUtilities;
import javax.swing.table.TableModel;

public class SpyProbe {
  public static void premain(String args, Instrumentation inst) {
    final String out = args;
    Thread t = new Thread(() -> run(out), "spy-probe");
    t.setDaemon(true);
    t.start();
  }

  private static JTable findTable(Component c) {
    if (c instanceof JTable) return (JTable) c;
    if (c instanceof Container) {
      for (Component k : ((Container) c).getComponents()) {
        JTable t = findTable(k);
        if (t != null) return t;
      }
    }
    return null;
  }

  private static void run(String out) {
    try {
      while (true) {
        Thread.sleep(500);
        final StringBuilder sb = new StringBuilder();
        SwingUtilities.invokeAndWait(() -> {
          for (Frame f : Frame.getFrames()) {
            if (!f.isShowing()) continue;
            JTable table = findTable(f);
            if (table == null) continue;
            TableModel m = table.getModel();
            sb.append("# window\t").append(f.getTitle()).append('\n');
            for (int c = 0; c < m.getColumnCount(); ++c) sb.append(c == 0 ? "# " : "\t").append(m.getColumnName(c));
            sb.append('\n');
            for (int r = 0; r < m.getRowCount(); ++r) {
              for (int c = 0; c < m.getColumnCount(); ++c) {
                if (c > 0) sb.append('\t');
                sb.append(String.valueOf(m.getValueAt(r, c)));
              }
              sb.append('\n');
            }
          }
        });
        String tmp = out + ".tmp";
        try (PrintStream ps = new PrintStream(new FileOutputStream(tmp), true, StandardCharsets.UTF_8)) {
          ps.print(sb);
        }
        new java.io.File(tmp).renameTo(new java.io.File(out));
      }
    } catch (Exception e) {
      System.err.println("spy-probe: " + e);
    }
  }
}
