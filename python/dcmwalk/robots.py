"""Robot files: `dcmwalk robots` (the bundled ones) and `dcmwalk robot check|mjcf` (docs/adding-a-robot.md).

`dcmwalk robot check FILE|NAME` loads the robot in both Pinocchio (the controller's model) and MuJoCo (the plant),
prints the two masses (they must agree to 1e-6 relative), the CoM and sole-pose differences, the joints with
their limits and home values, the foot rectangle, the CoM height and its offset from the feet's centre in the home
posture, then stands the robot in the plant (position servo holding the home posture) and reports fell / drift.
Exit status: 0 all good, 1 the robot fell or the masses disagree, 2 a bad robot file (the field is named).
"""
import json
import os

import yaml

from . import _core

MASS_TOLERANCE = 1e-6  # relative; MuJoCo's URDF import can drop bodies (e.g. a static root merged into the world)


def robots_dir():
    return os.path.join(os.environ.get("DCMWALK_DATA_DIR", os.path.join(os.path.dirname(__file__), "data")),
                        "robots")


def robot_override(robot):
    """The --set override that selects a robot (a bundled name or a robot file path)."""
    if robot and (os.sep in robot or robot.endswith(".yaml")):
        robot = os.path.abspath(robot)
    return [f"robot={robot}"] if robot else []


def add_robot_arg(p):
    p.add_argument("--robot", metavar="NAME|FILE",
                   help="robot: a bundled name (`dcmwalk robots`) or a robot YAML file (default icub_v2_5; "
                        "config field robot)")


def cmd_robots(args):
    for name in _core.bundled_robots():
        with open(os.path.join(robots_dir(), name + ".yaml")) as f:
            first = next((ln for ln in f if ln.startswith("#")), "# ")
            f.seek(0)
            data = yaml.safe_load(f)
        print(f"{name:14s} {data.get('description', '')}")
        print(f"{'':14s} {first.lstrip('# ').strip()}")
    print("use one with --robot NAME on any command; check a robot file with `dcmwalk robot check FILE|NAME`")
    return 0


def _print_check(r):
    ok_mass = r["mass_rel_diff"] <= MASS_TOLERANCE
    print(f"robot {r['robot']} ({r['file']})")
    print(f"  description      {r['description']} ({r['n_meshes']} meshes)")
    print(f"  mass             Pinocchio {r['mass_model_kg']:.6f} kg, MuJoCo {r['mass_plant_kg']:.6f} kg, "
          f"relative difference {r['mass_rel_diff']:.2e} ({'ok' if ok_mass else 'MISMATCH'}, bound 1e-6)")
    print(f"  CoM, soles       model vs plant {r['com_diff_m']:.2e} m, {r['sole_diff_m']:.2e} m (home posture)")
    print(f"  joints           {len(r['joints'])} controlled:")
    for j in r["joints"]:
        print(f"    {j['name']:24s} [{j['min_deg']:8.2f}, {j['max_deg']:8.2f}] deg, home {j['home_deg']:8.3f}")
    L, W, ox, oy = r["foot_geometry"]
    print(f"  feet             {L:.3f} x {W:.3f} m rectangle centred at ({ox:+.4f}, +-{oy:.4f}) m in the sole "
          f"frames, {r['feet_spacing_m']:.3f} m apart; F/T: {r['ft_sensors']}")
    print(f"  CoM (home)       {r['com_height_m']:.4f} m above the soles, {r['com_offset_x_m'] * 1000:+.1f} mm ahead "
          f"and {r['com_offset_y_m'] * 1000:+.1f} mm left of the feet's centre")
    s = r["stand"]
    state = f"FELL at {s['duration_s']:.2f} s ({s['fall_reason']})" if s["fell"] else \
        f"stood {s['duration_s']:.1f} s"
    print(f"  stand            {state}; base drift {s['base_drift_m'] * 1000:.2f} mm, CoM drift "
          f"{s['com_drift_m'] * 1000:.2f} mm, max tilt {s['max_tilt_deg']:.3f} deg")
    return ok_mass and not s["fell"]


def cmd_robot_check(args):
    o = robot_override(args.robot_file) + [f"scenario.seed={args.seed}"]
    if args.realism:
        o.append(f"sim.profile={args.realism}")
    r = json.loads(_core.robot_check_json(args.config, o + list(args.set), args.stand, []))
    if args.json:
        print(json.dumps(r, indent=2))
        ok = r["mass_rel_diff"] <= MASS_TOLERANCE and not r["stand"]["fell"]
    else:
        ok = _print_check(r)
    return 0 if ok else 1


def cmd_robot_mjcf(args):
    _core.write_description_mjcf(os.path.abspath(args.robot_file) if os.sep in args.robot_file else args.robot_file,
                                 args.out)
    print(f"wrote {args.out} (MuJoCo's MJCF of the description: mj_saveLastXML; point a robot file's "
          "`description:` at it)")
    return 0


def add_parsers(sub, add_config_args):
    r = sub.add_parser("robots", help="list the bundled robot files")
    r.set_defaults(func=cmd_robots)
    rb = sub.add_parser("robot", help="robot files: check one (Pinocchio vs MuJoCo, standing), export its MJCF")
    rsub = rb.add_subparsers(dest="robot_command", required=True, metavar="SUBCOMMAND")
    c = rsub.add_parser("check", help="load a robot in Pinocchio and MuJoCo, compare, stand it",
                        description=__doc__.split("\n\n")[1])
    c.add_argument("robot_file", metavar="FILE|NAME", help="a robot YAML file or a bundled robot name")
    c.add_argument("--stand", type=float, default=5.0, metavar="SECONDS", help="standing time [s] (default 5)")
    c.add_argument("--realism", choices=["ideal", "nominal", "harsh"],
                   help="realism profile of the standing test (default: the config's; masses compared at ideal)")
    c.add_argument("--seed", type=int, default=0)
    c.add_argument("--json", action="store_true", help="print the JSON result instead")
    add_config_args(c)
    c.set_defaults(func=cmd_robot_check)
    m = rsub.add_parser("mjcf", help="write the MJCF MuJoCo makes of a robot's description (mj_saveLastXML)")
    m.add_argument("robot_file", metavar="FILE|NAME")
    m.add_argument("out", metavar="OUT.xml")
    m.set_defaults(func=cmd_robot_mjcf)
