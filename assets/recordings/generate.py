#!/usr/bin/env python3
"""Generates the operator-hand recordings that drive the default trial (plain Python 3 stdlib).

    python3 assets/recordings/generate.py                      # write the four recordings here
    python3 assets/recordings/generate.py --reach-displacement-H 0.05,0.04,0.40 --strokes 4

Writes, next to this script (or to --out-dir); the defaults reproduce the shipped grasp_lift.csv and
sweep_loop.csv, while the shipped reach_clutch.csv and its Leap version were written by an earlier version
of this script (their header lines give the parameters), so write those elsewhere with --out-dir:
  reach_clutch.csv         reaching into the clutter with clutch presses: clutch, move, release, move
                           the hand back, clutch again (Eq. 5 adds up the clutched strokes)
  grasp_lift.csv           the default trial: a reach past the foam wall to the ball of soft_target_a, then
                           g_h ramps to 0.8*pi (the SoftHand closes), then a lift
  reach_clutch_leap.jsonl  the reach again as Leap v6 frames (device frame, mm, clutch as pinch), the
                           format `haptel record leap` writes; tests check it plays exactly like the CSV
  sweep_loop.csv           one clutched closed loop of the hand down among the obstacles and back to
                           where it started, released at both ends: played with `loop: true` it repeats
                           for as long as a trial runs (`haptel bench sim --runtime` times it)

Frames (plugins/input_leap/README.md "Frames"): L is the tracker frame, right-handed, metres, origin at
the Leap's top centre, x to the operator's right, y away from the operator, z up. H is the hand frame:
origin at the palm centre, z = hand direction (palm -> fingers), y = palm normal, x = y x z.

Why displacements are given in H: Eq. 5 makes the end effector's motion in its frame E equal to the
hand's motion in H, so a displacement in H is exactly what the robot's end effector does, expressed in
E at the first clutch engagement. The hand keeps its orientation (palm down, fingers forward), so a
stroke of d_H moves the palm by R_L_H0 d_H in L and the robot by d_H in E.
Every file states its parameters in '# key: value' comment lines that the tests read back.
"""

import argparse
import json
import math
import os

# The sweep's corners, in H (= E at the start pose: x down, y to the robot's left, z forward), m, for the
# shipped cluttered scenes. At the start pose the lowest point of the simulated SoftHand is its open
# thumb, hanging 7.5 cm below the palm at about (0.60, 0.11, 0.327) m in B, right above where both
# targets' walls (tops at 0.22 m) run. The hand travels 0.09 m down (thumb 1.7 cm above the walls) and
# drops to 0.107 m down (thumb a few mm into a wall's top: 0.104 m misses, 0.11 m trips a protective
# stop on the hard walls) to rub along target B's wall (x 0.32-0.62 m, left) and then target A's wall
# (y -0.31-0.01 m, right), back and forth twice each. The fingertips and the
# wrist stay above the pillars and the walls. Each scene feels one wall.
SWEEP_WAYPOINTS_H = ("0.09,0.056,0;0.107,0.056,0;0.107,0.056,-0.12;0.107,0.056,0;0.107,0.056,-0.12;0.09,0.056,-0.12;"
                     "0.09,-0.159,0;0.107,-0.159,0;0.107,-0.359,0;0.107,-0.159,0;0.107,-0.359,0;0.09,-0.359,0")

# Palm down, fingers forward: x_H = (1,0,0), y_H = (0,0,-1), z_H = (0,1,0) in L (columns of R_L_H0).
R_L_H0 = ((1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, -1.0, 0.0))  # rows
Q_L_H0 = (-math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5))  # (qx, qy, qz, qw): -90 degrees about x


def mat_vec(m, v):
    return tuple(sum(m[r][c] * v[c] for c in range(3)) for r in range(3))


def add(a, b):
    return tuple(x + y for x, y in zip(a, b))


def scale(a, s):
    return tuple(x * s for x in a)


def min_jerk(tau):
    """0 -> 1 with zero velocity and acceleration at both ends (the usual model of a reaching hand)."""
    tau = min(max(tau, 0.0), 1.0)
    return tau ** 3 * (10.0 - 15.0 * tau + 6.0 * tau ** 2)


class Timeline:
    """Piecewise script of the hand: each segment moves palm position and g_h from the current values."""

    def __init__(self, p0_L, g0):
        self.segments = []  # (t_start, duration, p_from, p_to, g_from, g_to, clutch)
        self.t = 0.0
        self.p = p0_L
        self.g = g0
        self.clutch = 0

    def hold(self, duration):
        self.move(duration, (0.0, 0.0, 0.0))

    def move(self, duration, d_L=(0.0, 0.0, 0.0), g_to=None):
        g_to = self.g if g_to is None else g_to
        p_to = add(self.p, d_L)
        self.segments.append((self.t, duration, self.p, p_to, self.g, g_to, self.clutch))
        self.t += duration
        self.p, self.g = p_to, g_to

    def set_clutch(self, on):
        self.clutch = 1 if on else 0

    def at(self, t):
        for (t0, dur, pa, pb, ga, gb, clutch) in self.segments:
            if t0 <= t < t0 + dur or (t0 + dur >= self.t and t >= t0):
                s = min_jerk((t - t0) / dur)
                return add(pa, scale(add(pb, scale(pa, -1.0)), s)), ga + (gb - ga) * s, clutch
        return self.p, self.g, self.clutch

    def samples(self, rate_hz):
        n = int(round(self.t * rate_hz))
        for k in range(n + 1):
            t = k / rate_hz
            p, g, clutch = self.at(t)
            yield t, p, g, clutch


def reach_strokes(tl, displacement_H, strokes, move_s, return_s):
    """Clutch, move d/N, release, move the hand back, clutch again; the last stroke stays put."""
    d_L = mat_vec(R_L_H0, scale(displacement_H, 1.0 / strokes))
    for k in range(strokes):
        tl.set_clutch(True)
        tl.hold(0.25)
        tl.move(move_s, d_L)
        tl.hold(0.25)
        tl.set_clutch(False)
        tl.hold(0.25)
        if k + 1 < strokes:
            tl.move(return_s, scale(d_L, -1.0))
            tl.hold(0.25)


def sweep_loop(tl, waypoints_H, speed):
    """Clutch, visit the waypoints (displacements from the start, in H = in E) one min-jerk segment each
    at a mean speed of `speed` (at least 0.5 s a segment), come back to the start, release. The path is
    closed, so every pass leaves the hand, and the robot following it (Eq. 5), where the pass began: a
    looped recording does not drift."""
    tl.set_clutch(True)
    tl.hold(0.25)
    at_H = (0.0, 0.0, 0.0)
    for w_H in list(waypoints_H) + [(0.0, 0.0, 0.0)]:
        step_H = add(w_H, scale(at_H, -1.0))
        length = math.sqrt(sum(c * c for c in step_H))
        tl.move(max(0.5, length / speed), mat_vec(R_L_H0, step_H))
        at_H = w_H
    tl.hold(0.25)
    tl.set_clutch(False)


def waypoints(text):
    """'x,y,z;x,y,z;...' -> a list of 3-vectors."""
    return [vec3(part) for part in text.split(";") if part.strip()]


def csv_text(name, tl, rate_hz, params):
    lines = [
        "# haptel recorded_poses CSV (plugins/input_recorded/README.md): operator hand samples in the tracker frame L",
        "# frame L: right-handed, metres; origin at the Leap's top centre; x to the operator's right, y away, z up",
        "# frame H: origin at the palm centre; z = hand direction (palm -> fingers), y = palm normal, x = y cross z",
        "# columns: t_s s; x_m,y_m,z_m palm position in L, m; qx,qy,qz,qw rotation L <- H (scalar last);",
        "#          g_h_rad grasp angle of Eq. 1, rad; tracking 0/1; clutch 0/1 (held = the robot follows)",
        "# generated by assets/recordings/generate.py; change its parameters and re-run instead of editing",
        "# recording: " + name,
    ]
    lines += ["# %s: %s" % (k, v) for k, v in params]
    lines.append("# duration_s: %.3f" % tl.t)
    lines.append("t_s,x_m,y_m,z_m,qx,qy,qz,qw,g_h_rad,tracking,clutch")
    q = Q_L_H0
    for t, p, g, clutch in tl.samples(rate_hz):
        lines.append("%.3f,%.6f,%.6f,%.6f,%.9f,%.9f,%.9f,%.9f,%.7f,1,%d" % (t, p[0], p[1], p[2], q[0], q[1], q[2], q[3], g, clutch))
    return "\n".join(lines) + "\n"


def L_to_D_mm(v_L, is_point):
    # v_D = R_D_L v_L with R_D_L = R_L_D^T: x_D = x_L, y_D = z_L, z_D = -y_L; points also m -> mm.
    s = 1000.0 if is_point else 1.0
    return [round(v_L[0] * s, 6), round(v_L[2] * s, 6), round(-v_L[1] * s, 6)] if is_point else \
        [round(v_L[0], 9), round(v_L[2], 9), round(-v_L[1], 9)]


def leap_frames_text(tl, rate_hz, base_us=1234567890):
    """The same motion as Leap v6 frames (protocols.md 3.1): reduced to the keys a frame always has plus
    the index finger (haptel reads only the index); pinchStrength carries the clutch."""
    x_H = tuple(R_L_H0[r][0] for r in range(3))
    y_H = tuple(R_L_H0[r][1] for r in range(3))
    z_H = tuple(R_L_H0[r][2] for r in range(3))
    out = []
    for k, (t, p, g, clutch) in enumerate(tl.samples(rate_hz)):
        dip_L = add(p, scale(z_H, 0.070))
        bone_L = add(scale(z_H, 0.020 * math.cos(g)), scale(y_H, 0.020 * math.sin(g)))  # bent towards the palm
        btip_L = add(dip_L, bone_L)
        palm = L_to_D_mm(p, True)
        frame = {
            "id": 1000 + k,
            "timestamp": base_us + int(round(t * 1e6)),
            "currentFrameRate": float(rate_hz),
            "hands": [{
                "id": 42, "type": "right", "confidence": 0.9,
                "palmPosition": palm, "stabilizedPalmPosition": palm,
                "palmNormal": L_to_D_mm(y_H, False), "direction": L_to_D_mm(z_H, False),
                "palmVelocity": [0.0, 0.0, 0.0], "pinchStrength": 0.95 if clutch else 0.05,
                "grabStrength": round(g / math.pi, 6), "timeVisible": round(t, 6),
            }],
            "pointables": [{
                "id": 421, "handId": 42, "type": 1, "extended": g < 0.5,
                "dipPosition": L_to_D_mm(dip_L, True), "btipPosition": L_to_D_mm(btip_L, True),
                "tipPosition": L_to_D_mm(add(btip_L, scale(bone_L, 0.15)), True),
            }],
            "gestures": [],
            "interactionBox": {"center": [0.0, 200.0, 0.0], "size": [235.0, 235.0, 147.0]},
        }
        out.append(json.dumps(frame, separators=(",", ":")))
    return "\n".join(out) + "\n"


def vec3(text):
    v = tuple(float(x) for x in text.split(","))
    if len(v) != 3:
        raise argparse.ArgumentTypeError("expected x,y,z")
    return v


def fmt3(v):
    return ",".join("%g" % x for x in v)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--out-dir", default=here)
    ap.add_argument("--start-L", type=vec3, default=(0.0, 0.0, 0.20), help="palm start in L, m")
    ap.add_argument("--reach-displacement-H", type=vec3, default=(0.0, 0.06, 0.36),
                    help="total end-effector displacement of the reach, in H (= in E), m")
    ap.add_argument("--strokes", type=int, default=3, help="clutched strokes the reach is split into")
    ap.add_argument("--approach-H", type=vec3, default=(0.0, 0.0, 0.0),
                    help="a first clutched stroke before the reach (e.g. over an obstacle), in H, m")
    # The grasp's path, in H (= E at the start pose: x down, y to the robot's left, z forward): a first
    # stroke down and slightly back, still clear of soft_target_a's foam wall, then one to where the palm
    # is over the ball (the palm lies ~9 cm ahead of the end effector), the hand pushing the wall aside.
    # Found by a search over the first stroke's end in the simulated scene. The trial succeeds on seeds
    # 1-10, and still on seeds 1-4 with the first stroke's end moved 1 cm along any axis.
    ap.add_argument("--grasp-approach-H", type=vec3, default=(0.165, 0.035, -0.05),
                    help="the grasp's first clutched stroke, in H, m (0,0,0: none)")
    ap.add_argument("--grasp-displacement-H", type=vec3, default=(0.155, -0.31, 0.10),
                    help="reach after that stroke, before the grasp, in H, m")
    ap.add_argument("--grasp-strokes", type=int, default=1)
    ap.add_argument("--lift-H", type=vec3, default=(-0.15, 0.0, 0.0),
                    help="lift after the grasp, in H, m (up is -x_E at the start pose)")
    ap.add_argument("--g-open", type=float, default=0.10, help="relaxed index, rad")
    ap.add_argument("--g-closed-fraction", type=float, default=0.8, help="closed g_h as a fraction of pi")
    ap.add_argument("--rate", type=float, default=50.0, help="CSV samples per second")
    ap.add_argument("--leap-rate", type=float, default=20.0, help="Leap frames per second")
    ap.add_argument("--move-s", type=float, default=2.0, help="duration of one clutched stroke")
    ap.add_argument("--return-s", type=float, default=1.5, help="duration of the hand's way back, released")
    # The sweep (robot at the shipped scenes' start pose: E has x down, y to the robot's left, z forward,
    # so a waypoint (down, left, forward) of the hand is the same displacement of the end effector).
    ap.add_argument("--sweep-waypoints-H", type=waypoints, default=waypoints(SWEEP_WAYPOINTS_H),
                    help="the sweep's corners as displacements from the start in H (= in E), m: 'x,y,z;x,y,z;...'")
    ap.add_argument("--sweep-speed", type=float, default=0.08, help="mean speed of the hand along the sweep, m/s")
    a = ap.parse_args()

    # Reach into the clutter with clutch presses.
    approach = any(abs(c) > 0 for c in a.approach_H)
    reach = Timeline(a.start_L, a.g_open)
    reach.hold(1.0)
    if approach:
        reach_strokes(reach, a.approach_H, 1, a.move_s, a.return_s)
    reach_strokes(reach, a.reach_displacement_H, a.strokes, a.move_s, a.return_s)
    reach.hold(0.75)
    reach_total = add(a.approach_H, a.reach_displacement_H)
    reach_params = [("displacement_H_m", fmt3(reach_total)), ("strokes", a.strokes + (1 if approach else 0)),
                    ("start_L_m", fmt3(a.start_L)), ("g_h_rad", "%g" % a.g_open)]

    # Reach, close the hand (Eq. 1 angle up to 0.8 pi), lift, release the clutch with the hand closed.
    grasp_approach = any(abs(c) > 0 for c in a.grasp_approach_H)
    grasp = Timeline(a.start_L, a.g_open)
    grasp.hold(1.0)
    if grasp_approach:
        reach_strokes(grasp, a.grasp_approach_H, 1, a.move_s, a.return_s)
    reach_strokes(grasp, a.grasp_displacement_H, a.grasp_strokes, a.move_s, a.return_s)
    grasp.set_clutch(True)
    grasp.hold(0.3)
    g_closed = a.g_closed_fraction * math.pi
    grasp.move(1.5, g_to=g_closed)
    grasp.hold(0.5)
    grasp.move(2.0, mat_vec(R_L_H0, a.lift_H))
    grasp.hold(1.0)
    grasp.set_clutch(False)
    grasp.hold(1.0)
    grasp_params = [("displacement_H_m", fmt3(add(a.grasp_approach_H, a.grasp_displacement_H))),
                    ("strokes", a.grasp_strokes + (1 if grasp_approach else 0)),
                    ("lift_H_m", fmt3(a.lift_H)), ("g_h_closed_rad", "%.6f" % g_closed),
                    ("start_L_m", fmt3(a.start_L))]

    # A closed loop among the obstacles, for looped playback.
    sweep = Timeline(a.start_L, a.g_open)
    sweep.hold(0.5)
    sweep_loop(sweep, a.sweep_waypoints_H, a.sweep_speed)
    sweep.hold(0.5)
    sweep_params = [("waypoints_H_m", ";".join(fmt3(w) for w in a.sweep_waypoints_H)),
                    ("speed_m_s", "%g" % a.sweep_speed), ("start_L_m", fmt3(a.start_L)), ("g_h_rad", "%g" % a.g_open)]

    files = {
        "reach_clutch.csv": csv_text("reach_clutch", reach, a.rate, reach_params),
        "grasp_lift.csv": csv_text("grasp_lift", grasp, a.rate, grasp_params),
        "reach_clutch_leap.jsonl": leap_frames_text(reach, a.leap_rate),
        "sweep_loop.csv": csv_text("sweep_loop", sweep, a.rate, sweep_params),
    }
    for name, text in files.items():
        path = os.path.join(a.out_dir, name)
        with open(path, "w", newline="\n") as f:
            f.write(text)
        print("wrote %s (%d lines)" % (path, text.count("\n")))


if __name__ == "__main__":
    main()
