// lcm-spy's decoder without its window (tests/lcm/lcm_bindings_test.py): for each event of
// an LCM log, the fingerprint (its first 8 bytes) is looked up in lcm.spy.LCMTypeDatabase --
// the class lcm-spy itself uses, which finds the types in the jars on the classpath -- and
// the message is decoded by the type's DataInput constructor, as lcm-spy's subscriber does.
// Prints one line per event: CHANNEL CLASS field=value ... (arrays as [a, b, ...]; int8
// arrays that hold text, as text).
import java.io.ByteArrayInputStream;
import java.io.DataInput;
import java.io.DataInputStream;
import java.io.EOFException;
import java.lang.reflect.Field;
import java.lang.reflect.Modifier;
import java.util.Arrays;

public class SpyDecode {
  static String show(Object v) {
    if (v instanceof double[]) return Arrays.toString((double[]) v);
    if (v instanceof float[]) return Arrays.toString((float[]) v);
    if (v instanceof long[]) return Arrays.toString((long[]) v);
    if (v instanceof int[]) return Arrays.toString((int[]) v);
    if (v instanceof short[]) return Arrays.toString((short[]) v);
    if (v instanceof boolean[]) return Arrays.toString((boolean[]) v);
    if (v instanceof byte[]) {
      byte[] b = (byte[]) v;
      int n = 0;
      while (n < b.length && b[n] != 0) ++n;
      return "\"" + new String(b, 0, n, java.nio.charset.StandardCharsets.US_ASCII) + "\"";
    }
    return String.valueOf(v);
  }

  public static void main(String[] args) throws Exception {
    lcm.spy.LCMTypeDatabase db = new lcm.spy.LCMTypeDatabase();
    lcm.logging.Log log = new lcm.logging.Log(args[0], "r");
    int events = 0;
    for (;;) {
      lcm.logging.Log.Event e;
      try {
        e = log.readNext();
      } catch (EOFException end) {
        break;
      }
      ++events;
      long fingerprint = new DataInputStream(new ByteArrayInputStream(e.data)).readLong();
      Class<?> c = db.getClassByFingerprint(fingerprint);
      if (c == null) {
        System.out.println(e.channel + " UNKNOWN fingerprint=" + Long.toHexString(fingerprint));
        continue;
      }
      Object o = c.getConstructor(DataInput.class).newInstance(new DataInputStream(new ByteArrayInputStream(e.data)));
      StringBuilder line = new StringBuilder(e.channel + " " + c.getName());
      for (Field f : c.getFields()) {
        if (Modifier.isStatic(f.getModifiers())) continue;
        line.append(' ').append(f.getName()).append('=').append(show(f.get(o)).replace(" ", ""));
      }
      System.out.println(line);
    }
    System.out.println("events=" + events);
  }
}
