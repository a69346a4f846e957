"""Does the hot h's response to the clump pin set 5's void edges? Two probes of hydra's h update.

    python benchmarks/hot_h_probes.py --arm ARM --run DIR [--jobs 2]  # set 5, four means, 3 seeds
    python benchmarks/hot_h_probes.py --arm ARM --collect DIR         # DIR's runs -> the JSON
    python benchmarks/hot_h_probes.py --arm ARM [--write]             # the JSON -> the markdown

docs/mechanism_plan.md fixed each test and its rules before its runs. hydra's h update counts
every particle within 2 h_i and relaxes h towards N_SPH of them. The arms (ARMS):
- ``clump_blind``: a hot particle's count leaves out the clump's particles ("The clump-blind h
  probe");
- ``frozen_hot``: a hot particle's count is set to N_SPH, so that hydra's update leaves its h
  where the glass put it, the unperturbed h ("The frozen hot h bracket").
The clump's own particles count everything, as before; the density, the forces and every other
choice are spf's. The engine is not changed: spf.terms.density_sum is wrapped in this process
only, and after each call the hot particles' N_neigh, which the next step's hydra update reads,
is altered as the arm says. The clump's particles are told from the hot ones by their mass
(drag_fixed gives each species one mass; a call on particles of one mass, the glass's or the
clump's relaxation, is left alone).

The defaults are the full tier's own set-5 runs (reports/full, or the staged rebuild's folder
given by --defaults), read by the report's code (comparisons.drag.mechanism.measure), and the
probe's runs are read by the same code, so the two differ by the count alone.
"""

import argparse
import json
import shutil
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPOSITORY = HERE.parent
RESULTS = HERE / "results"
DEFAULT_RUNS = REPOSITORY / "reports" / "full" / "drag_fixed"
PAPER_K_OVER_H = 2.4  # Tittley+2001 sec. 5.1.4, set 5: kernel 1.4e36 / harmonic 0.6e36 dyne
MEANS = ("kernel", "arithmetic", "geometric", "harmonic")
QUANTITIES = ("K/H", "S", "E", "2 h_clump",
              *(f"{q} {m}" for q in ("drag", "edge", "nominal", "h_edge/h_hot", "N_edge",
                                     "h_clump", "r_half end") for m in MEANS))


def _species(mass):
    """(hot, clump) masks from the particle masses, or None for particles of one mass."""
    masses, counts = np.unique(mass, return_counts=True)
    if len(masses) == 1:
        return None
    if len(masses) != 2:
        raise ValueError(f"hot_h_probes: {len(masses)} particle masses, expected 2")
    clump = mass == masses[np.argmin(counts)]
    return ~clump, clump


def clump_counts(position, h, lengths, hot, clump):
    """For each hot particle, the clump particles within its 2 h_i (periodic images included)."""
    box = np.asarray(lengths, dtype=float)
    finite = np.isfinite(box)
    reach2 = 4.0 * h[hot] ** 2
    inside = np.zeros(int(hot.sum()), dtype=np.int64)
    for c in position[clump]:  # ~100 clump particles: one vector pass over the hot ones each
        d = position[hot] - c
        d[:, finite] -= box[finite] * np.round(d[:, finite] / box[finite])
        inside += (np.einsum("ij,ij->i", d, d) < reach2)
    return inside


def probed(density_sum, arm, n_sph):
    """density_sum, then the hot particles' N_neigh altered as ``arm`` says (ARMS)."""
    def wrapped(position, mass, h, offsets, index, lengths, symmetrisation, kernel, density,
                neighbour_count, *rest, **options):
        density_sum(position, mass, h, offsets, index, lengths, symmetrisation, kernel, density,
                    neighbour_count, *rest, **options)
        species = _species(mass)
        if species is None:
            return
        hot, clump = species
        if arm == "clump_blind":
            neighbour_count[hot] -= clump_counts(position, h, lengths, hot, clump)
        else:
            neighbour_count[hot] = n_sph
    return wrapped


ARMS = {"clump_blind": "clump-blind h", "frozen_hot": "frozen hot h",
        "h_limit": "h change limited"}  # the cases' prefix
PATCHED = ("clump_blind", "frozen_hot")  # the arms that alter N_neigh; the others set options
SETTING = {"h_limit": {"h_change_limit": 0.001}}  # an arm's engine options (spf.physics.Hydro)
WHAT = {"clump_blind": ("The clump-blind h probe", "the hot particles' N_neigh for hydra's h "
                        "update leaves out the clump's particles", "the hot h ignores the clump",
                        "a clump-blind h"),
        "frozen_hot": ("The frozen hot h bracket", "the hot particles' N_neigh for hydra's h "
                       "update is N_SPH, so their h stays the glass's", "the hot h is frozen",
                       "a frozen hot h"),
        "h_limit": ("The h-change limit at 0.1 %", "hydra's h update may change h by at most "
                    "0.1 % per step (Hydro.h_change_limit 0.001), the engine's own option",
                    "h changes slowly", "h's change limited to 0.1 % per step")}
# (plan's section, what it does, edges', spread's)


def cases(arm):
    from comparisons.drag import cases as drag_cases

    return drag_cases.set5_setting_cases(ARMS[arm], [SETTING.get(arm, {})])


def run_one(item):
    arm, name, overrides, out = item
    import spf.terms
    from comparisons.harness.runner import resolve_params, run_scene
    from comparisons.scenes import drag_fixed

    if arm in PATCHED:
        n_sph = resolve_params(drag_fixed, overrides).n_sph
        spf.terms.density_sum = probed(spf.terms.density_sum, arm, n_sph)
    run_scene(drag_fixed, overrides, out_dir=out, progress=False, case=name, force=True,
              write_snapshots=False)
    return name


def run(arm, folder, jobs):
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    todo = [(arm, name, overrides,
             folder / name.replace(" ", "_").replace("|", "").replace("__", "_"))
            for name, overrides in cases(arm).items()]
    todo = [t for t in todo if not (t[3] / "metrics.json").exists()]
    with ProcessPoolExecutor(jobs) as pool:
        for name in pool.map(run_one, todo):
            print(f"[hot_h_probes] done: {name}", flush=True)


def summaries(folder):
    return [json.loads(p.read_text()) for p in sorted(Path(folder).glob("*/metrics.json"))]


def ablation_models(folder):
    from comparisons.drag import ablation
    from comparisons.scenes import drag_fixed

    return ablation.claiming_models(summaries(folder), drag_fixed.Params)


def measured(folder, setting=None):
    """mechanism.measure's quantities of the set-5 runs in ``folder`` at ``setting`` (engine
    options; None: the scene's defaults), with each mean's drag in 1e35 dyne. A setting the
    report does not list is added to mechanism.SETTINGS for the call."""
    from comparisons.drag import cases as drag_cases
    from comparisons.drag import mechanism
    from comparisons.scenes import drag_fixed

    label = drag_cases.setting_label(setting or {})
    listed = mechanism.SETTINGS
    if setting and setting not in listed:
        mechanism.SETTINGS = (*listed, setting)
    try:
        models = ablation_models(folder)
        found = mechanism.measure(models, drag_fixed.Params).get(label)
        by_mean = mechanism.setting_models(models, drag_fixed.Params).get(label)
    finally:
        mechanism.SETTINGS = listed
    if found is not None:
        for name in MEANS:
            found[f"drag {name}"] = mechanism._mean_and_error(by_mean[name].values("drag")
                                                              / 1e35)
    return found


def record_path(arm, suffix):
    return RESULTS / f"hot_h_probe_{arm}.{suffix}"


def stored_runs(arm):
    """The committed copies of an arm's runs (metrics, parameters, log; no figures)."""
    return RESULTS / "hot_h_probes" / arm


def keep(folder, arm):
    """Copy the runs' metrics.json, params.json and run.log into stored_runs(arm)."""
    target = stored_runs(arm)
    for metrics in sorted(Path(folder).glob("*/metrics.json")):
        case = target / metrics.parent.name
        case.mkdir(parents=True, exist_ok=True)
        for name in ("metrics.json", "params.json", "run.log"):
            shutil.copyfile(metrics.parent / name, case / name)
    return target


def collect(arm, folder, defaults):
    folder = keep(folder, arm)
    probe = measured(folder, SETTING.get(arm))
    base = measured(defaults)
    if probe is None or base is None:
        raise SystemExit(f"hot_h_probes: set 5 in all four means missing in "
                         f"{folder if probe is None else defaults}")
    runs = summaries(folder)
    from comparisons.drag import mechanism
    from comparisons.scenes import drag_fixed

    default_runs = [run.summary for model in mechanism.setting_models(
        ablation_models(defaults), drag_fixed.Params)["defaults"].values()
        for run in model.realisations]
    record = {"arm": arm, "probe_folder": _relative(folder),
              "defaults_folder": _relative(Path(defaults).resolve()),
              "code_hash": sorted({s["code_hash"] for s in runs}),
              "defaults_code_hash": sorted({s["code_hash"] for s in default_runs}),
              "git_revision": sorted({s["git_revision"] for s in runs}),
              "wall_s": sum(s["wall_s"] for s in runs), "runs": len(runs),
              "probe": {q: list(probe[q]) for q in QUANTITIES + ("E nominal",)},
              "defaults": {q: list(base[q]) for q in QUANTITIES + ("E nominal",)},
              "pinning": {"probe": probe["pinning"], "defaults": base["pinning"]}}
    record_path(arm, "json").write_text(json.dumps(record, indent=1) + "\n")
    return record


def verdicts(record):
    """The rules of docs/mechanism_plan.md's probe, from the record."""
    from comparisons.drag import mechanism

    found = {"defaults": {q: tuple(v) for q, v in record["defaults"].items()},
             "probe": {q: tuple(v) for q, v in record["probe"].items()}}
    _, _, condition, setting = WHAT[record["arm"]]
    separation = mechanism.rise(found, "E", "probe")
    edges = ("undecided" if not np.isfinite(separation) else
             f"the edges separate when {condition}"
             if separation > mechanism.PINNING_SIGNIFICANCE else "the edges stay together")
    spread = mechanism.spread_verdict(found, "probe", setting)
    return record["pinning"]["probe"], edges, separation, spread


def information(record):
    """The probe's drags against the paper's and the steps of set 5's order, in standard errors
    of the difference (information, beside the rules)."""
    from comparisons.drag import stats

    probe = record["probe"]
    ratios = ", ".join(f"{m} {probe[f'drag {m}'][0] / PAPER_DRAGS[m]:.3g}" for m in PAPER_DRAGS)
    steps = ", ".join(
        f"{a} - {b} {stats.significance(*probe[f'drag {a}'], *probe[f'drag {b}']):+.2g}"
        for a, b in zip(MEANS, MEANS[1:]))
    return (f"Information: the probe's drags over the paper's: {ratios}; the steps of the "
            f"order kernel > arithmetic > geometric > harmonic in standard errors of the "
            f"difference: {steps}.")


def _relative(path):
    path = Path(path)
    return str(path.relative_to(REPOSITORY)) if path.is_relative_to(REPOSITORY) else str(path)


def _cell(pair):
    value, error = pair
    return f"{value:.3g}" + (f" ± {error:.2g}" if np.isfinite(error) else "")


def markdown(record):
    pinning, edges, separation, spread = verdicts(record)
    k_over_h = record["probe"]["K/H"]
    arm = record["arm"]
    section, what, _, _ = WHAT[arm]
    lines = [f"# {section} (set 5, T = 1e8 K, Mach 1)", "",
             f"Generated by `python3 benchmarks/hot_h_probes.py --arm {arm} --write` from "
             f"{record_path(arm, 'json').name}: {what} (docs/mechanism_plan.md, \"{section}\": "
             "the test and its rules, fixed before the runs). An experiment on the mechanism, "
             + ("patched from outside the engine" if arm in PATCHED else
                "through the scene's own parameter (the full tier runs the same setting among "
                "the mechanism's, cases.MECHANISM_H_CHANGE_LIMITS)")
             + ": it judges no engine and enters no report verdict. "
             f"{record['runs']} runs, run code {', '.join(record['code_hash'])} (the engine "
             f"unchanged; revision {', '.join(record['git_revision'])}, '-dirty' for edits "
             "outside the hashed run code; the defaults' runs: "
             f"{', '.join(record['defaults_code_hash'])}), "
             f"{record['wall_s'] / 3600:.2f} h of run time; the defaults are the full tier's "
             f"set-5 runs in `{_relative(record['defaults_folder'])}`.", "",
             "## The rules' verdicts", "",
             f"1. pinning at the probe: **{pinning}** (E = {_cell(record['probe']['E'])}; pinned "
             f"1, following the mean {record['probe']['E nominal'][0]:.3g}).",
             f"2. **{edges}** (E moved by {separation:+.2f} standard errors of the difference "
             "from the defaults').",
             f"3. **{spread}**; K/H {_cell(k_over_h)} against the paper's {PAPER_K_OVER_H} "
             "(information).", "", information(record), "",
             "## The quantities (mean ± standard error over the three seeds)", "",
             f"| quantity | defaults | {ARMS[arm]} |", "|---|---|---|"]
    lines += [f"| {q} | {_cell(record['defaults'][q])} | {_cell(record['probe'][q])} |"
              for q in QUANTITIES]
    lines += ["", f"![set 5's drag and void edge per mean]({FIGURE.name})", "",
              "Drags in 1e35 dyne (the paper's: kernel 14, arithmetic 10, harmonic 6); edges, "
              "nominal 2 h_ij (of the unperturbed h_hot and h_clump), 2 h_clump, h_clump and "
              "r_half in kpc; h at the edge in units of the "
              "unperturbed h_hot; N at the edge in particles; K/H the kernel-averaged drag over "
              "the harmonic one; S = R_eff(arithmetic) / R_eff(harmonic); E = edge(arithmetic) / "
              "edge(harmonic)."]
    return "\n".join(lines) + "\n"


FIGURE = RESULTS / "hot_h_probes.png"
STYLE = {"clump_blind": ("tab:blue", "D"), "frozen_hot": ("tab:orange", "s"),
         "h_limit": ("tab:green", "^")}  # colour, marker
LEGEND = {"h_limit": "h's change <= 0.1 % per step"}
PAPER_DRAGS = {"kernel": 14.0, "arithmetic": 10.0, "harmonic": 6.0}  # 1e35 dyne, sec. 5.1.4


def figure(records, path=FIGURE):
    """Set 5's drag and void edge per mean: the defaults, each arm recorded, the paper's drags
    and each mean's nominal 2 h_ij."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from comparisons.common.plotting import save_figure

    arms = [("defaults", records[0]["defaults"], "0.3", "o")]
    arms += [(LEGEND.get(r["arm"], ARMS[r["arm"]]), r["probe"], *STYLE[r["arm"]])
             for r in records]
    x = np.arange(len(MEANS))
    fig, (drag, edge) = plt.subplots(1, 2, figsize=(10, 4))
    for k, (label, found, colour, marker) in enumerate(arms):
        shift = (k - (len(arms) - 1) / 2) * 0.12
        for axis, quantity in ((drag, "drag"), (edge, "edge")):
            values = [found[f"{quantity} {m}"] for m in MEANS]
            axis.errorbar(x + shift, [v for v, _ in values],
                          yerr=[e if np.isfinite(e) else 0.0 for _, e in values], color=colour,
                          marker=marker, ls="none", capsize=3, label=label)
    paper = [PAPER_DRAGS.get(m, np.nan) for m in MEANS]
    drag.plot(x, paper, "k_", ms=22, mew=2, label="Tittley+2001 sec. 5.1.4")
    nominal = [records[0]["defaults"][f"nominal {m}"][0] for m in MEANS]
    edge.plot(x, nominal, "k_", ms=22, mew=2, label="nominal 2 h_ij (unperturbed h)")
    edge.axhline(records[0]["defaults"]["2 h_clump"][0], color="0.5", ls=":", lw=1,
                 label="2 h_clump")
    for axis, ylabel in ((drag, "drag [1e35 dyne]"), (edge, "void edge [kpc]")):
        axis.set_xticks(x, MEANS)
        axis.set_ylabel(ylabel)
        low, high = axis.get_ylim()
        axis.set_ylim(low, high + 0.35 * (high - low))  # room for the legend above the points
        axis.legend(fontsize=7, ncol=2, loc="upper center")
    drag.set_title("set 5 (1e8 K, Mach 1): drag, mean ± SE of 3 seeds", fontsize=9)
    edge.set_title("hot gas's void edge about the clump", fontsize=9)
    fig.text(0.01, 0.005, "benchmarks/hot_h_probes.py from "
             + ", ".join(record_path(r["arm"], "json").name for r in records)
             + "; run code " + ", ".join(sorted({h for r in records for h in r["code_hash"]})),
             fontsize=7, color="0.35")
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    save_figure(fig, path)
    plt.close(fig)
    return path


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--arm", choices=ARMS, required=True, help="the probe (see above)")
    parser.add_argument("--run", metavar="DIR", help="run the probe's 12 cases into DIR "
                        "(finished ones are kept)")
    parser.add_argument("--jobs", type=int, default=1, help="cases at once (default 1)")
    parser.add_argument("--collect", metavar="DIR", help="read DIR's runs into the JSON record")
    parser.add_argument("--defaults", metavar="DIR", default=str(DEFAULT_RUNS),
                        help="the defaults' set-5 runs (default reports/full/drag_fixed)")
    parser.add_argument("--write", action="store_true", help="write the markdown record")
    args = parser.parse_args(argv)
    if args.run:
        run(args.arm, args.run, args.jobs)
    if args.collect:
        collect(args.arm, args.collect, args.defaults)
    if args.write or not (args.run or args.collect):
        text = markdown(json.loads(record_path(args.arm, "json").read_text()))
        if args.write:
            record_path(args.arm, "md").write_text(text)
            recorded = [json.loads(record_path(a, "json").read_text()) for a in ARMS
                        if record_path(a, "json").exists()]
            figure(recorded)
        print(text)


if __name__ == "__main__":
    sys.exit(main())
