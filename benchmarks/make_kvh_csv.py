#!/usr/bin/env python3
"""Writes a KVH 1750 CSV log as loggers write it, for the benchmarks.

    make_kvh_csv.py ROWS OUT.csv [RATE_HZ]

1 kHz by default; gyro (deg/s) and accelerometer (g) values in %.9e
exponent form, white noise around a constant (seed fixed: the same bytes
every time). Mixed in, as real files have them: every 13th value
"-0.000000000e+00", every 17th row with 17-digit mantissas ("%.16e"),
every 29th row in fixed notation with a long mantissa (20 decimals).
"""
import random
import sys


def main():
    rows = int(sys.argv[1])
    out = sys.argv[2]
    rate_hz = float(sys.argv[3]) if len(sys.argv) > 3 else 1000.0
    rng = random.Random(17)
    gauss = rng.gauss
    with open(out, "w") as f:
        f.write("KVH 1750 IMU\nData rate (Hz): %g\nRotation format: RATE\n"
                % rate_hz)
        f.write("Time (s),Sequence,Gyro X (deg/s),Gyro Y (deg/s),"
                "Gyro Z (deg/s),Accel X (g),Accel Y (g),Accel Z (g),"
                "Temperature (C),Status\n")
        chunk = []
        k = 0
        for i in range(rows):
            values = [gauss(0.0, 5e-3), gauss(0.0, 5e-3), gauss(4e-3, 5e-3),
                      gauss(0.0, 1e-4), gauss(0.0, 1e-4), gauss(1.0, 1e-4)]
            if i % 17 == 0:
                fmt = "%.16e"
            elif i % 29 == 0:
                fmt = "%.20f"
            else:
                fmt = "%.9e"
            fields = []
            for v in values:
                k += 1
                fields.append("-0.000000000e+00" if k % 13 == 0 else fmt % v)
            chunk.append("%.6f,%d,%s,31.50,119\n"
                         % (i / rate_hz, i % 128, ",".join(fields)))
            if len(chunk) == 10000:
                f.write("".join(chunk))
                chunk = []
        f.write("".join(chunk))


if __name__ == "__main__":
    main()
