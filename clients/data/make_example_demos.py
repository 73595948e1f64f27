#!/usr/bin/python3
"""Writes demos/peg2d/*.csv: example 2-D peg-in-hole demonstrations for seekctl and the tests.

They are synthetic: a model of a blind teacher, not recordings. The teacher starts with the peg
pressed on the surface (press force ~12 N), offset from an unseen hole, and sweeps loops of
growing radius around a drifting belief of where the hole is, with hand tremor, until the peg
drops into the hole (z falls by 6 mm). The F/T reading is what the world pushes back: the surface
normal force (+fz) plus Coulomb friction against the motion (mu 0.3) and sensor noise.
seek-sim's scripted demonstrator replaces these with simulated recordings.

Run: /usr/bin/python3 clients/data/make_example_demos.py
"""
import math
import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "demos", "peg2d")

MU = 0.3
PRESS = 12.0       # N
PERIOD = 0.01      # s
CLEARANCE = 0.0015 # m: the peg drops when it is this close to the hole centre


def demonstrate(rng, start, hole, speed, irregular):
    """One search from `start` (world frame, m) until the peg is within CLEARANCE of `hole`."""
    p = np.array(start, dtype=float)
    belief = p + 0.35 * (np.array(hole) - p) + rng.normal(0, 0.003, 2)
    t = 0.0
    angle = rng.uniform(0, 2 * math.pi)
    radius = 0.001
    pitch = 0.0025  # m between loops of the spiral
    rows = []
    dropped_at = None
    while t < 60.0:
        # An Archimedean spiral around the belief, which drifts slowly (the teacher is blind).
        dangle = speed * PERIOD / max(radius, 0.002)
        angle += dangle
        radius += pitch * dangle / (2 * math.pi)
        belief += rng.normal(0, 0.00003, 2)
        target = belief + radius * np.array([math.cos(angle), math.sin(angle)])
        step = target - p
        norm = np.linalg.norm(step)
        if norm > speed * PERIOD * 1.5:
            step *= speed * PERIOD * 1.5 / norm
        step += rng.normal(0, 0.00004, 2)  # tremor
        p = p + step
        velocity = step / PERIOD
        v = np.linalg.norm(velocity)
        friction = -MU * PRESS * velocity / v if v > 1e-6 else np.zeros(2)
        in_hole = np.linalg.norm(p - np.array(hole)) < CLEARANCE
        if in_hole and dropped_at is None:
            dropped_at = t
        z = 0.0 if dropped_at is None else -min(0.006, (t - dropped_at) * 0.02)
        fz = PRESS if dropped_at is None else 2.0
        f = friction + rng.normal(0, 0.3, 2)
        rows.append((t, p[0], p[1], z, f[0], f[1], fz + rng.normal(0, 0.3)))
        if dropped_at is not None and t - dropped_at > 0.4:
            break
        dt = PERIOD * (1 + rng.uniform(-0.3, 0.3)) if irregular else PERIOD
        t = round(t + dt, 6)
    return rows


def main():
    os.makedirs(OUT, exist_ok=True)
    rng = np.random.default_rng(20190520)
    hole = (0.412, 0.051)
    teachers = [
        ("teacher_a_north.csv", (0.412 + 0.004, 0.051 + 0.022), 0.012, False),
        ("teacher_b_west.csv", (0.412 - 0.021, 0.051 + 0.006), 0.010, False),
        ("teacher_c_south_irregular.csv", (0.412 + 0.008, 0.051 - 0.019), 0.015, True),
    ]
    for name, start, speed, irregular in teachers:
        rows = demonstrate(rng, start, hole, speed, irregular)
        with open(os.path.join(OUT, name), "w") as out:
            out.write("t,x,y,z,fx,fy,fz\n")
            for r in rows:
                out.write("%.6f,%.6f,%.6f,%.6f,%.3f,%.3f,%.3f\n" % r)
        print(f"{name}: {len(rows)} samples, {rows[-1][0]:.2f} s")


if __name__ == "__main__":
    main()
