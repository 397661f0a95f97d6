"""The `dcmwalk` command. Exit status: 0 success, 1 the robot fell / a run failed, 2 bad input."""
import argparse
import sys

from . import _core, __version__


def _add_config_args(p):
    p.add_argument("--config", action="append", default=[], metavar="FILE",
                   help="YAML config file (repeatable; later files override earlier ones)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override one field, e.g. --set planner.step_length_max=0.3 (repeatable)")


def cmd_config(args):
    if args.dump:
        print(_core.default_config_yaml(), end="")
    else:
        print(_core.resolve_config(args.config, args.set), end="")
    return 0


def build_parser():
    p = argparse.ArgumentParser(prog="dcmwalk", description=(
        "DCM-based walking for humanoid robots (Romualdi et al., Humanoids 2018): footstep and DCM planning, "
        "DCM MPC / instantaneous control, ZMP-CoM control, whole-body QP-IK, on a MuJoCo plant."))
    p.add_argument("--version", action="version", version=f"dcmwalk {__version__}")
    sub = p.add_subparsers(dest="command", required=True)
    c = sub.add_parser("config", help="print the default or the resolved configuration")
    c.add_argument("--dump", action="store_true", help="print the full default config with units and ranges")
    _add_config_args(c)
    c.set_defaults(func=cmd_config)
    return p


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (_core.ConfigError, _core.PlanError) as e:
        print(f"dcmwalk: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("dcmwalk: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
