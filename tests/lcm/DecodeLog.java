// Decodes an mrqp telemetry log with the generated Java types (as lcm-spy would) and prints
// one line per type: "TYPE COUNT", then "failures N", "unknown N" and a few decoded values.
import java.io.EOFException;
import java.lang.reflect.Constructor;
import java.util.Map;
import java.util.TreeMap;

public class DecodeLog {
  static final String[] TYPES = {
    "run_info_t", "entity_state_t", "robot_command_t", "contact_wrenches_t", "com_t",
    "task_errors_t", "fsm_state_t", "solver_stats_t", "contact_event_t", "mocap_frame_t"};

  public static void main(String[] args) throws Exception {
    Map<Long, Constructor<?>> byFingerprint = new TreeMap<>();
    for (String t : TYPES) {
      Class<?> c = Class.forName("mrqp_lcm." + t);
      byFingerprint.put(c.getField("LCM_FINGERPRINT").getLong(null), c.getConstructor(byte[].class));
    }
    lcm.logging.Log log = new lcm.logging.Log(args[0], "r");
    Map<String, Integer> counts = new TreeMap<>();
    int failures = 0, unknown = 0;
    Double firstComZ = null;
    long lastStateTick = -1;
    String scenario = null;
    while (true) {
      lcm.logging.Log.Event e;
      try {
        e = log.readNext();
      } catch (EOFException eof) {
        break;
      }
      if (e.data.length < 8) { unknown++; continue; }
      long fp = java.nio.ByteBuffer.wrap(e.data, 0, 8).getLong();
      Constructor<?> ctor = byFingerprint.get(fp);
      if (ctor == null) { unknown++; continue; }
      Object msg;
      try {
        msg = ctor.newInstance((Object) e.data);
      } catch (Exception ex) {
        failures++;
        continue;
      }
      String name = msg.getClass().getSimpleName();
      counts.merge(name, 1, Integer::sum);
      if (msg instanceof mrqp_lcm.com_t && firstComZ == null) firstComZ = ((mrqp_lcm.com_t) msg).com[2];
      if (msg instanceof mrqp_lcm.entity_state_t) lastStateTick = ((mrqp_lcm.entity_state_t) msg).tick;
      if (msg instanceof mrqp_lcm.run_info_t) scenario = ((mrqp_lcm.run_info_t) msg).scenario;
    }
    for (Map.Entry<String, Integer> c : counts.entrySet()) System.out.println(c.getKey() + " " + c.getValue());
    System.out.println("failures " + failures);
    System.out.println("unknown " + unknown);
    System.out.println("first_com_z " + firstComZ);
    System.out.println("last_state_tick " + lastStateTick);
    System.out.println("scenario " + scenario);
  }
}
