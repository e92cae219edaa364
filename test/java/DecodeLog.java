// Decodes an LCM log of unveil messages with LCM's Java library and the types
// jar that lcm-spy uses: a real LCM client that is not our C++ code.
//   java -cp lcm.jar:unveil_lcm_types.jar:decode_log.jar DecodeLog run.lcm
// prints one line per message, its channel and a few fields.
import java.io.EOFException;
import java.io.IOException;

public class DecodeLog {
  public static void main(String[] args) throws IOException {
    lcm.logging.Log log = new lcm.logging.Log(args[0], "r");
    int count = 0;
    while (true) {
      lcm.logging.Log.Event event;
      try {
        event = log.readNext();
      } catch (EOFException end) {
        break;
      }
      String line;
      switch (event.channel) {
        case "UNVEIL_TWIST": {
          unveil.twist_t m = new unveil.twist_t(event.data);
          line = String.format("twist utime=%d v=%.3f,%.3f,%.3f w=%.3f,%.3f,%.3f", m.utime, m.v[0], m.v[1], m.v[2],
                               m.w[0], m.w[1], m.w[2]);
          break;
        }
        case "UNVEIL_CLOUD": {
          unveil.labelled_cloud_t m = new unveil.labelled_cloud_t(event.data);
          int ooi = 0;
          for (byte label : m.label) ooi += label == unveil.labelled_cloud_t.LABEL_OOI ? 1 : 0;
          line = String.format("cloud frame=%d points=%d ooi=%d fx=%.1f z0=%.3f", m.frame, m.num_points, ooi, m.fx,
                               m.z[0]);
          break;
        }
        case "UNVEIL_ROBOT_STATE": {
          unveil.robot_state_t m = new unveil.robot_state_t(event.data);
          line = String.format("robot q1=%.3f q6=%.3f stopped=%d", m.q[0], m.q[5], m.stopped);
          break;
        }
        case "UNVEIL_SERVO_STATUS": {
          unveil.servo_status_t m = new unveil.servo_status_t(event.data);
          line = String.format("status state=%d reason=%d n=%d active_pairs=%d theta=%.4f quiet_since=%d", m.state,
                               m.reason, m.n, m.active_pairs, m.theta, m.quiet_since_utime);
          break;
        }
        case "UNVEIL_SERVO_PARAMS": {
          unveil.servo_params_t m = new unveil.servo_params_t(event.data);
          line = String.format("params controller=%s json=%s", m.controller, m.parameters_json);
          break;
        }
        case "UNVEIL_ROBOT_STATUS": {
          unveil.robot_status_t m = new unveil.robot_status_t(event.data);
          line = String.format("robot status mode=%d safety_mode=%d states=%d reason=%s", m.mode, m.safety_mode,
                               m.states, m.reason);
          break;
        }
        default:
          line = "unknown channel " + event.channel;
      }
      System.out.println(line);
      ++count;
    }
    System.out.println("decoded " + count + " messages");
  }
}
