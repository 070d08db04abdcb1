"""The Python package against the command line, measured in one run (not a test; not in CI).

(a) `hashi.run` against `hashi run` on the chapter-4 transit
    (examples/kim2003-ch4-three-axle-transit.toml): the whole call (the CLI: the process, its
    reading, the run and its folder without plots; Python: Scenario.load + run),
    several repetitions, medians and their ratio; also `hashi.run` followed by `.write(DIR,
    plots=False)`, the same work as the CLI's.
(b) A Dask study on a LocalCluster (2 worker processes, 1 thread each) against
    `hashi mcs --threads 2` on the chapter-4 study with 200 samples x 4 variants = 800 jobs,
    then 1 worker against `--threads 1`: jobs per second, medians of interleaved repetitions,
    and their ratio (the cluster's start-up is not counted; its workers' CPU time is read from
    them). Each repetition also checks that the merged samples.csv equals the CLI's.

Printed with each figure: the load average (os.getloadavg) before and after, and the CPU time
each side had (resource.getrusage of the children for the CLI; process times for Python and the
Dask workers), so that a result taken on a busy machine can be told from an idle one.

Usage: python crates/hashi-py/bench/bench_python_vs_cli.py [--hashi target/release/hashi]
       [--repetitions 5] [--study-repetitions 3]
Needs: the `hashi` package, dask[distributed], a release `hashi` binary.
"""

from __future__ import annotations

import argparse
import os
import pathlib
import re
import resource
import statistics
import subprocess
import tempfile
import time

import hashi

ROOT = pathlib.Path(__file__).resolve().parents[3]
TRANSIT = ROOT / "examples" / "kim2003-ch4-three-axle-transit.toml"
STUDY = ROOT / "examples" / "kim2003-ch4-deck-impact-mcs.toml"
SAMPLES = 200  # the 200 samples, x 4 variants = 800 jobs


def load() -> str:
    one, five, fifteen = os.getloadavg()
    return f"load average {one:.2f} {five:.2f} {fifteen:.2f} ({os.cpu_count()} CPUs)"


def children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def own_cpu() -> float:
    times = os.times()
    return times.user + times.system


def run_cli(arguments) -> tuple[float, float]:
    """(wall s, CPU s) of one `hashi ...` process."""
    before, start = children_cpu(), time.perf_counter()
    subprocess.run(arguments, cwd=ROOT, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start, children_cpu() - before


def run_python(call) -> tuple[float, float]:
    before, start = own_cpu(), time.perf_counter()
    call()
    return time.perf_counter() - start, own_cpu() - before


def transit(binary: str, repetitions: int, scratch: pathlib.Path) -> None:
    print(f"(a) transit {TRANSIT.relative_to(ROOT)}, {repetitions} repetitions each; {load()}")
    cli, python, written = [], [], []
    for repetition in range(repetitions):  # interleaved, so a change of load hits all three
        out = scratch / f"run-{repetition}"
        cli.append(run_cli([binary, "run", str(TRANSIT), "--out", str(out), "--no-plots"]))
        python.append(run_python(lambda: hashi.run(hashi.Scenario.load(TRANSIT))))
        folder = scratch / f"python-run-{repetition}"
        written.append(run_python(lambda: hashi.run(hashi.Scenario.load(TRANSIT)).write(folder, plots=False)))
    for name, figures in (("hashi run", cli), ("hashi.run", python), ("+ .write", written)):
        walls = [wall for wall, _ in figures]
        cpus = [cpu for _, cpu in figures]
        print(
            f"  {name:<10} wall median {statistics.median(walls):.3f} s (min {min(walls):.3f}, max {max(walls):.3f}); "
            f"CPU median {statistics.median(cpus):.3f} s"
        )
    median = lambda figures: statistics.median(wall for wall, _ in figures)  # noqa: E731
    print(
        f"  wall-time ratios to hashi run: hashi.run {median(python) / median(cli):.3f}, "
        f"hashi.run + write (the same folder, no plots) {median(written) / median(cli):.3f}; {load()}"
    )


def study(binary: str, scratch: pathlib.Path, repetitions: int) -> None:
    from dask.distributed import Client, LocalCluster

    import hashi.dask

    text = STUDY.read_text()
    text = re.sub(r"(?m)^samples = \d+", f"samples = {SAMPLES}", text)
    text = re.sub(r'(?m)^scenario = "', f'scenario = "{STUDY.parent}/', text)
    path = scratch / "study.toml"
    path.write_text(text)
    jobs = hashi.Study.load(path).job_count
    print(f"(b) study {STUDY.relative_to(ROOT)} with {SAMPLES} samples: {jobs} jobs, {repetitions} repetitions; {load()}")
    for workers in (2, 1):  # both sides' default (two threads, two workers), then one thread each
        cli_rates, dask_rates, same = [], [], True
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
            with Client(cluster) as client:
                client.wait_for_workers(workers)
                worker_cpu = lambda: sum(client.run(own_cpu).values())  # noqa: E731
                for repetition in range(repetitions):  # interleaved, so a change of load hits both
                    out = scratch / f"mcs-{workers}-{repetition}"
                    wall, cpu = run_cli([binary, "mcs", str(path), "--out", str(out), "--threads", str(workers), "--no-plots"])
                    cli_rates.append(jobs / wall)
                    print(f"  hashi mcs --threads {workers}: {wall:.2f} s wall, {cpu:.2f} s CPU, {jobs / wall:.1f} jobs/s")
                    before_workers, before_own, start = worker_cpu(), own_cpu(), time.perf_counter()
                    result = hashi.dask.run_study(path, client)
                    wall = time.perf_counter() - start
                    spent, own = worker_cpu() - before_workers, own_cpu() - before_own
                    dask_rates.append(jobs / wall)
                    same = same and result.csv() == (out / "samples.csv").read_text()
                    print(
                        f"  hashi.dask on {workers} worker(s) x 1 thread: {wall:.2f} s wall, {spent:.2f} s CPU in the "
                        f"workers (+{own:.2f} s in this process), {jobs / wall:.1f} jobs/s"
                    )
        cli_rate, dask_rate = statistics.median(cli_rates), statistics.median(dask_rates)
        print(
            f"  {workers} thread(s): median {cli_rate:.1f} (CLI) and {dask_rate:.1f} (Dask) jobs/s; "
            f"Dask / CLI throughput ratio {dask_rate / cli_rate:.3f}; samples.csv equal to the CLI's every time: {same}; "
            f"{load()}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--hashi", default=os.environ.get("HASHI_BIN", str(ROOT / "target" / "release" / "hashi")))
    parser.add_argument("--repetitions", type=int, default=5)
    parser.add_argument("--study-repetitions", type=int, default=3)
    arguments = parser.parse_args()
    print(f"hashi {hashi.__version__}; {arguments.hashi}")
    with tempfile.TemporaryDirectory() as scratch:
        transit(arguments.hashi, arguments.repetitions, pathlib.Path(scratch))
        study(arguments.hashi, pathlib.Path(scratch), arguments.study_repetitions)


if __name__ == "__main__":
    main()
