// A live LCM client that is not our C++ code: subscribes to the servo's
// twist and status channels with LCM's Java library and the types jar, decodes
// every message for SECONDS, and prints what it got.
//   java -Djava.net.preferIPv4Stack=true -cp lcm.jar:unveil_lcm_types.jar:decode_log.jar Listen URL SECONDS
import java.io.IOException;

public class Listen implements lcm.lcm.LCMSubscriber {
  int twists = 0, statuses = 0, undecodable = 0;
  int lastState = -1, maxN = 0;
  double maxSpeed = 0;

  public synchronized void messageReceived(lcm.lcm.LCM lcm, String channel, lcm.lcm.LCMDataInputStream ins) {
    try {
      if (channel.equals("UNVEIL_TWIST")) {
        unveil.twist_t m = new unveil.twist_t(ins);
        maxSpeed = Math.max(maxSpeed, Math.sqrt(m.v[0] * m.v[0] + m.v[1] * m.v[1] + m.v[2] * m.v[2]));
        ++twists;
      } else {
        unveil.servo_status_t m = new unveil.servo_status_t(ins);
        lastState = m.state;
        maxN = Math.max(maxN, m.n);
        ++statuses;
      }
    } catch (IOException e) {
      ++undecodable;
    }
  }

  public static void main(String[] args) throws Exception {
    lcm.lcm.LCM lcm = new lcm.lcm.LCM(args[0]);
    Listen listener = new Listen();
    lcm.subscribe("UNVEIL_TWIST", listener);
    lcm.subscribe("UNVEIL_SERVO_STATUS", listener);
    Thread.sleep((long) (Double.parseDouble(args[1]) * 1000));
    synchronized (listener) {
      System.out.printf("java listener: twists %d status %d undecodable %d max_n %d last_state %d max_speed %.3f%n",
                        listener.twists, listener.statuses, listener.undecodable, listener.maxN,
                        listener.lastState, listener.maxSpeed);
    }
    lcm.close();
    System.exit(0);
  }
}
