"""Per-seed outcomes of the iCub progressions (issue 23): babble stages saturated, touching
generalised within the touch stage, the figures' forms, a stacking schema, Table 5.4's pattern,
and the placements made up to the step touching generalised. Reuses
``pschema.report.tables.stage_facts`` / ``seed_pattern`` and ``pschema.report.checks.FORMS``.

    for s in $(seq 0 19) $(seq 100 119) $(seq 200 219); do
      nice -n 5 pschema run curricula/icub_official_stacking.yaml --seed $s --perception state \
          --out OUT/seed_$s --quiet; done
    python bench/touch_stage_facts.py OUT      # prints k/20 per seed set, writes OUT/facts.json

Columns: ``touch`` a generalised touching schema appeared in the touch stage; ``touch_form``,
``point``, ``grasp`` the forms of Fig. 5.3/5.7, 5.10, 5.14; ``stack`` exactly one stacking schema
(Fig. 5.44's form) and a stack seen; ``stack_schema`` a stacking schema (Table 5.4's bar);
``pattern`` Table 5.4's per-stage pattern.
"""
import json
import sys
from pathlib import Path

from pschema.report import checks, tables


def facts(run_dir: Path) -> dict:
    run = checks.Run(run_dir)
    rows = run.summary["stages"]
    sf = tables.stage_facts(run)
    forms = {n: checks.outcome(f, run) for n, f in checks.FORMS["icub_stacking"].items()}
    babble = all(r["end_reason"] == "saturation" for r in rows if r["stage"] in (
        "eye saccades", "head movements", "reaching, elbow constrained", "reaching, elbow released"))
    touch_gen = False
    gen_at = None
    for m in run.messages("/agent/schemas"):
        if m["kind"] == "generalised" and m["stage"] == "learning to touch":
            post = [a["obs"] for alt in m["schema"]["post"] for a in alt] if m.get("schema") else []
            if any(o["type"] == "touch" for o in post) and not touch_gen:
                touch_gen = True
                gen_at = int(m["step"])
    # placements in the touch stage up to the step touching generalised (the stage-start one
    # included; a placement made after that step's learning does not count)
    before = [m for m in run.messages("/caregiver/event") if m["stage"] == "learning to touch"
              and m["response"] in ("place", "move") and (gen_at is None or int(m["step"]) < gen_at)]
    tstage = next(r for r in rows if r["stage"] == "learning to touch")
    from pschema.curriculum.thesis import load_thesis_results
    trows = load_thesis_results()["table_5_4"]["rows"]
    pat = tables.seed_pattern(rows, [t["stage"] for t in trows]) == tables.thesis_pattern(trows)
    return {"pattern": pat, "stack_schema": bool(sf["stacking_schema"]), "babble": babble, "touch": touch_gen,
            "point": forms["pointing (Fig. 5.10)"] is None, "grasp": forms["grasping (Fig. 5.14)"] is None,
            "stack": forms["stacking (Fig. 5.44)"] is None and sf["rates"].get("stacking objects", {}).get("stacked", 0) > 0,
            "touch_form": forms["touching (Fig. 5.3/5.7)"] is None,
            "touch_gen_step": sf["gen_step"].get("learning to touch"), "touch_placements": tstage["placements"],
            "touch_steps": tstage["steps"], "placements_before_gen": len(before) if touch_gen else None, "touch_end": tstage["end_reason"]}

if __name__ == "__main__":
    root = Path(sys.argv[1])
    res = {}
    for d in sorted(root.glob("*/*/*/summary.json")):
        seed = int(d.parents[2].name.split("_")[1])
        res[seed] = facts(d.parent)
    for lo in (0, 100, 200):
        sub = {s: v for s, v in res.items() if lo <= s < lo + 20}
        if not sub:
            continue
        line = " ".join(f"{k} {sum(v[k] for v in sub.values())}/{len(sub)}" for k in
                        ("babble", "touch", "touch_form", "point", "grasp", "stack", "stack_schema", "pattern"))
        miss = [s for s, v in sub.items() if not v["touch"]]
        pl = [v["touch_placements"] for v in sub.values()]
        pb = [v["placements_before_gen"] for v in sub.values() if v["placements_before_gen"] is not None]
        from collections import Counter
        print(f"seeds {lo}-{lo+19}: {line}  touch misses {miss}  touch-stage placements {sum(pl)/len(pl):.2f} ({min(pl)}-{max(pl)})"
              f"  placements before touching generalised {dict(sorted(Counter(pb).items()))}")
    (root / "facts.json").write_text(json.dumps(res, indent=1))
