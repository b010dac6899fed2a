// The test harness of tools/spy (tests/tools/spy_test.sh): runs lcm-spy (lcm.spy.Spy, the packaged one) in this JVM with
// the airtube message types on the class path, lets it listen for a while, then reads its
// channel table from the inside: every channel heard, the Java class it was decoded with (none
// when lcm-spy does not know the type) and its decode errors. It opens the viewer of one channel
// (the decoded fields of its last message), saves a screenshot of the whole display, prints one
// line per channel and exits 0 only if every expected channel was decoded without an error.
//
//   java -cp lcm.jar:jchart2d.jar:airtube_lcmtypes.jar:airtube_spy_check.jar \
//     lcm.spy.AirtubeSpyCheck --lcm-url URL --seconds S --screenshot PNG --view CHANNEL \
//     [--expect CHANNEL]...
//
// It lives in lcm.spy because lcm-spy keeps its channel list package-private.
package lcm.spy;

import java.awt.GraphicsEnvironment;
import java.awt.Rectangle;
import java.awt.Robot;
import java.awt.image.BufferedImage;
import java.io.File;
import java.util.ArrayList;
import java.util.List;
import javax.imageio.ImageIO;
import javax.swing.SwingUtilities;

public final class AirtubeSpyCheck {
  private AirtubeSpyCheck() {}

  public static void main(String[] args) throws Exception {
    String url = null, png = null, view = null;
    double seconds = 5;
    List<String> expected = new ArrayList<>();
    for (int i = 0; i < args.length; ++i) {
      String a = args[i];
      if (i + 1 >= args.length) throw new IllegalArgumentException("no value after " + a);
      switch (a) {
        case "--lcm-url": url = args[++i]; break;
        case "--seconds": seconds = Double.parseDouble(args[++i]); break;
        case "--screenshot": png = args[++i]; break;
        case "--view": view = args[++i]; break;
        case "--expect": expected.add(args[++i]); break;
        default: throw new IllegalArgumentException("unknown option " + a);
      }
    }
    if (url == null || png == null) throw new IllegalArgumentException("--lcm-url and --screenshot are required");

    final String lcmUrl = url;
    final Spy[] spy = new Spy[1];
    SwingUtilities.invokeAndWait(() -> {
      try {
        spy[0] = new Spy(lcmUrl);
      } catch (java.io.IOException e) {
        throw new RuntimeException(e);
      }
    });
    Thread.sleep((long) (seconds * 1000));

    // What lcm-spy heard and decoded while only listening (the check is on this): a viewer
    // opened later is updated from LCM's thread while Swing draws it, and lcm-spy counts an
    // exception there as an error of the channel, which is the viewer's, not the message's.
    final List<String> lines = new ArrayList<>();
    final int[] failures = {0};
    final java.util.Map<String, Integer> errorsListening = new java.util.HashMap<>();
    SwingUtilities.invokeAndWait(() -> {
      for (ChannelData cd : spy[0].channelList) {
        errorsListening.put(cd.name, cd.nerrors);
        lines.add(String.format("channel %s type %s received %d errors %d", cd.name,
            cd.cls == null ? "?" : cd.cls.getName(), cd.nreceived, cd.nerrors));
      }
      for (String name : expected) {
        ChannelData found = null;
        for (ChannelData cd : spy[0].channelList) {
          if (cd.name.equals(name)) found = cd;
        }
        if (found == null) {
          lines.add("MISSING " + name + ": lcm-spy did not list it");
          ++failures[0];
        } else if (found.cls == null || found.nerrors > 0 || found.nreceived == 0) {
          lines.add("UNDECODED " + name + ": type " + (found.cls == null ? "unknown" : found.cls.getName())
              + ", " + found.nerrors + " errors");
          ++failures[0];
        }
      }
    });
    for (String l : lines) System.out.println(l);

    // The viewer of one channel beside the list: its last message decoded field by field.
    final String viewName = view;
    SwingUtilities.invokeAndWait(() -> {
      for (ChannelData cd : spy[0].channelList) {
        if (cd.name.equals(viewName)) {
          spy[0].createViewer(cd);
          if (cd.viewerFrame != null) cd.viewerFrame.setBounds(500, 0, 760, 1000);
        }
      }
    });
    Thread.sleep(2000);  // the viewer draws the next messages
    // A detailed chart of one field (what a click on its sparkline opens): the chart library
    // (jchart2d) must load and draw on this Java.
    final String[] chartResult = {"no sparkline to chart"};
    SwingUtilities.invokeAndWait(() -> {
      for (ChannelData cd : spy[0].channelList) {
        if (!cd.name.equals(viewName) || cd.viewer == null) continue;
        for (ObjectPanel.SparklineData sp : cd.viewer.visibleSparklines) {
          if (!sp.name.contains("position_m[2]")) continue;
          try {
            cd.viewer.displayDetailedChart(sp, false, false);
            chartResult[0] = "chart of " + sp.name + " open";
          } catch (Throwable t) {
            chartResult[0] = "CHART FAILED for " + sp.name + ": " + t;
          }
        }
      }
    });
    System.out.println(chartResult[0]);
    if (!chartResult[0].startsWith("chart of")) ++failures[0];
    Thread.sleep(2000);  // the chart fills with the next messages
    SwingUtilities.invokeAndWait(() -> {
      for (ChannelData cd : spy[0].channelList) {
        int before = errorsListening.getOrDefault(cd.name, 0);
        if (cd.nerrors > before) {
          System.out.println("viewer: " + (cd.nerrors - before) + " update errors on " + cd.name
              + " while its viewer opened (lcm-spy updates it from LCM's thread)");
        }
      }
    });

    Rectangle screen = GraphicsEnvironment.getLocalGraphicsEnvironment().getMaximumWindowBounds();
    BufferedImage shot = new Robot().createScreenCapture(screen);
    ImageIO.write(shot, "png", new File(png));
    System.out.println("screenshot " + png + " " + shot.getWidth() + "x" + shot.getHeight());
    System.exit(failures[0] == 0 ? 0 : 1);
  }
}
