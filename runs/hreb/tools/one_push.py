"""run one SS right push: arch force seed outdir [extra overrides...]"""
import json, os, sys, shutil
from dcmwalk import _core, cli, pushes
arch, force, seed, out = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), sys.argv[4]
extra = sys.argv[5:]
direction = os.environ.get("DIR", "right"); phase = os.environ.get("PHASE", "single_support")
defaults = cli._command_defaults()
dcm, wb = arch.split("+")
base = [f"dcm_controller.type={dcm}", f"wholebody.mode={wb}"] + extra
os.makedirs(out, exist_ok=True)
sched = pushes.walking_schedule([], base, defaults, out)[phase]
cell = {"schedule": sched, "direction": direction, "phase": phase, "base_overrides": base}
s = json.loads(_core.walk_json([], pushes.run_overrides(cell, force, seed), out, None, defaults))
print(json.dumps({k: s.get(k) for k in ("fell", "fall_time_s", "fall_reason", "failed")}), "push at", sched["push_time_s"])
