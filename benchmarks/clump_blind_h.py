"""Does the hot h's response to the clump pin set 5's void edges? The clump-blind h probe.

    python benchmarks/clump_blind_h.py --run DIR [--jobs 2]   # set 5, four means, three seeds
    python benchmarks/clump_blind_h.py --collect DIR          # DIR's runs -> clump_blind_h.json
    python benchmarks/clump_blind_h.py [--write]              # the JSON -> clump_blind_h.md

docs/mechanism_plan.md, "The clump-blind h probe", fixed the test and its rules before these
runs. hydra's h update counts every particle within 2 h_i; here a hot particle's count leaves
out the clump's particles (the clump's own particles count everything; the density, the
forces and every other choice are spf's). The engine is not changed: spf.terms.density_sum is
wrapped in this process only, and after each call the clump particles within 2 h_i of each hot
particle are subtracted from its N_neigh, which the next step's hydra update reads. The
clump's particles are told from the hot ones by their mass (drag_fixed gives each species one
mass; a call on particles of one mass, the glass's or the clump's relaxation, is left alone).

The defaults are the full tier's own set-5 runs (reports/full, or the staged rebuild's folder
given by --defaults), read by the report's code (comparisons.drag.mechanism.measure), and the
probe's runs are read by the same code, so the two differ by the count alone.
"""

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPOSITORY = HERE.parent
RECORD = HERE / "results" / "clump_blind_h.json"
MARKDOWN = HERE / "results" / "clump_blind_h.md"
DEFAULT_RUNS = REPOSITORY / "reports" / "full" / "drag_fixed"
PAPER_K_OVER_H = 2.4  # Tittley+2001 sec. 5.1.4, set 5: kernel 1.4e36 / harmonic 0.6e36 dyne
QUANTITIES = ("K/H", "S", "E", "2 h_clump",
              *(f"{q} {m}" for q in ("edge", "h_edge/h_hot", "N_edge", "h_clump", "r_half end")
                for m in ("kernel", "arithmetic", "geometric", "harmonic")))


def clump_blind(density_sum):
    """density_sum, then N_neigh of each hot particle without the clump particles within 2 h_i
    (the lighter species' count is untouched)."""
    def wrapped(position, mass, h, offsets, index, lengths, symmetrisation, kernel, density,
                neighbour_count, *rest, **options):
        density_sum(position, mass, h, offsets, index, lengths, symmetrisation, kernel, density,
                    neighbour_count, *rest, **options)
        masses, counts = np.unique(mass, return_counts=True)
        if len(masses) == 1:
            return
        if len(masses) != 2:
            raise ValueError(f"clump_blind: {len(masses)} particle masses, expected 2")
        clump_mass = masses[np.argmin(counts)]
        clump = mass == clump_mass
        box = np.asarray(lengths, dtype=float)
        hot = np.flatnonzero(~clump)
        reach2 = 4.0 * h[hot] ** 2
        inside = np.zeros(hot.size, dtype=np.int64)
        for c in position[clump]:  # ~100 clump particles: one vector pass over the hot ones each
            d = position[hot] - c
            finite = np.isfinite(box)
            d[:, finite] -= box[finite] * np.round(d[:, finite] / box[finite])
            inside += (np.einsum("ij,ij->i", d, d) < reach2)
        neighbour_count[hot] -= inside
    return wrapped


def cases():
    from comparisons.drag import cases as drag_cases

    return drag_cases.set5_setting_cases("clump-blind h", [{}])


def run_one(item):
    name, overrides, out = item
    import spf.terms
    from comparisons.harness.runner import run_scene
    from comparisons.scenes import drag_fixed

    spf.terms.density_sum = clump_blind(spf.terms.density_sum)
    run_scene(drag_fixed, overrides, out_dir=out, progress=False, case=name, force=True,
              write_snapshots=False)
    return name


def run(folder, jobs):
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    todo = [(name, overrides, folder / name.replace(" ", "_").replace("|", "").replace("__", "_"))
            for name, overrides in cases().items()]
    todo = [t for t in todo if not (t[2] / "metrics.json").exists()]
    with ProcessPoolExecutor(jobs) as pool:
        for name in pool.map(run_one, todo):
            print(f"[clump_blind_h] done: {name}", flush=True)


def summaries(folder):
    return [json.loads(p.read_text()) for p in sorted(Path(folder).glob("*/metrics.json"))]


def measured(folder):
    """mechanism.measure's quantities of the set-5 runs in ``folder`` (their "defaults" entry:
    the runs carry the scene's default parameters)."""
    from comparisons.drag import ablation, mechanism
    from comparisons.scenes import drag_fixed

    found = mechanism.measure(ablation.claiming_models(summaries(folder), drag_fixed.Params),
                              drag_fixed.Params)
    return found.get("defaults")


def collect(folder, defaults):
    probe = measured(folder)
    base = measured(defaults)
    if probe is None or base is None:
        raise SystemExit(f"clump_blind_h: set 5 in all four means missing in "
                         f"{folder if probe is None else defaults}")
    runs = summaries(folder)
    record = {"probe_folder": str(folder), "defaults_folder": str(defaults),
              "code_hash": sorted({s["code_hash"] for s in runs}),
              "git_revision": sorted({s["git_revision"] for s in runs}),
              "wall_s": sum(s["wall_s"] for s in runs), "runs": len(runs),
              "probe": {q: list(probe[q]) for q in QUANTITIES + ("E nominal",)},
              "defaults": {q: list(base[q]) for q in QUANTITIES + ("E nominal",)},
              "pinning": {"probe": probe["pinning"], "defaults": base["pinning"]}}
    RECORD.write_text(json.dumps(record, indent=1) + "\n")
    return record


def verdicts(record):
    """The rules of docs/mechanism_plan.md's probe, from the record."""
    from comparisons.drag import mechanism

    found = {"defaults": {q: tuple(v) for q, v in record["defaults"].items()},
             "probe": {q: tuple(v) for q, v in record["probe"].items()}}
    separation = mechanism.rise(found, "E", "probe")
    edges = ("undecided" if not np.isfinite(separation) else
             "the edges separate when the hot h ignores the clump"
             if separation > mechanism.PINNING_SIGNIFICANCE else "the edges stay together")
    spread = mechanism.spread_verdict(found, "probe", "a clump-blind h")
    return record["pinning"]["probe"], edges, separation, spread


def _cell(pair):
    value, error = pair
    return f"{value:.3g}" + (f" ± {error:.2g}" if np.isfinite(error) else "")


def markdown(record):
    pinning, edges, separation, spread = verdicts(record)
    k_over_h = record["probe"]["K/H"]
    lines = ["# The clump-blind h probe (set 5, T = 1e8 K, Mach 1)", "",
             "Generated by `python3 benchmarks/clump_blind_h.py --write` from clump_blind_h.json. "
             "The hot particles' N_neigh for hydra's h update leaves out the clump's particles "
             "(docs/mechanism_plan.md, \"The clump-blind h probe\": the test and its rules, "
             "fixed before the runs). An experiment on the mechanism, patched from outside the "
             "engine: it judges no engine and enters no report verdict. "
             f"{record['runs']} runs, run code {', '.join(record['code_hash'])} (the engine "
             f"unchanged; revision {', '.join(r[:12] for r in record['git_revision'])}), "
             f"{record['wall_s'] / 3600:.2f} h of run time; the defaults are the full tier's "
             f"set-5 runs in `{Path(record['defaults_folder']).relative_to(REPOSITORY)}`.", "",
             "## The rules' verdicts", "",
             f"1. pinning at the probe: **{pinning}** (E = {_cell(record['probe']['E'])}; pinned "
             f"1, following the mean {record['probe']['E nominal'][0]:.3g}).",
             f"2. **{edges}** (E moved by {separation:+.2f} standard errors of the difference "
             "from the defaults').",
             f"3. **{spread}**; K/H {_cell(k_over_h)} against the paper's {PAPER_K_OVER_H} "
             "(information).", "",
             "## The quantities (mean ± standard error over the three seeds)", "",
             "| quantity | defaults | clump-blind h |", "|---|---|---|"]
    lines += [f"| {q} | {_cell(record['defaults'][q])} | {_cell(record['probe'][q])} |"
              for q in QUANTITIES]
    lines += ["", "Edges, 2 h_clump, h_clump and r_half in kpc; h at the edge in units of the "
              "unperturbed h_hot; N at the edge in particles; K/H the kernel-averaged drag over "
              "the harmonic one; S = R_eff(arithmetic) / R_eff(harmonic); E = edge(arithmetic) / "
              "edge(harmonic)."]
    return "\n".join(lines) + "\n"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--run", metavar="DIR", help="run the probe's 12 cases into DIR "
                        "(finished ones are kept)")
    parser.add_argument("--jobs", type=int, default=1, help="cases at once (default 1)")
    parser.add_argument("--collect", metavar="DIR", help="read DIR's runs into the JSON record")
    parser.add_argument("--defaults", metavar="DIR", default=str(DEFAULT_RUNS),
                        help="the defaults' set-5 runs (default reports/full/drag_fixed)")
    parser.add_argument("--write", action="store_true", help="write the markdown record")
    args = parser.parse_args(argv)
    if args.run:
        run(args.run, args.jobs)
    if args.collect:
        collect(args.collect, args.defaults)
    if args.write or not (args.run or args.collect):
        text = markdown(json.loads(RECORD.read_text()))
        if args.write:
            MARKDOWN.write_text(text)
        print(text)


if __name__ == "__main__":
    sys.exit(main())
