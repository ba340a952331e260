#!/usr/bin/env python3
"""Speed-up of Python threads calling wavebuoy.simulate (the GIL is released during a run).

Runs the same N cases (Table 1, 60 s, the flywheel inertia varied) sequentially and on a
ThreadPoolExecutor with 1, 2, ... threads, checks that every threaded result equals the
sequential one, and prints the median wall time of each, the speed-up over sequential, and the
process CPU time over wall time (how many cores the threads kept busy at once; on a machine shared
with other work the speed-up is capped by the cores actually free, this ratio less so).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_threads.py
    PYTHONPATH=build/python /usr/bin/python3 bench/python_threads.py --runs 200 --threads 1,2,4
"""

import argparse
import os
import statistics
import time
from concurrent.futures import ThreadPoolExecutor

import wavebuoy


def case(i, runs, timeseries):
    """One run of the study: Table 1 with the inertia spread over 0.05 .. 0.5 kg m^2."""
    inertia = 0.05 + 0.45 * i / max(1, runs - 1)
    return wavebuoy.simulate(pto__inertia=inertia, timeseries=timeseries)


def timed(fn):
    """(wall time, CPU time of the process, result) of fn()."""
    t0, c0 = time.perf_counter(), time.process_time()
    out = fn()
    return time.perf_counter() - t0, time.process_time() - c0, out


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=100, help="cases per measurement")
    parser.add_argument("--threads", default="1,2", help="thread counts, comma-separated")
    parser.add_argument("--repeat", type=int, default=5, help="measurements (median reported)")
    parser.add_argument("--no-timeseries", action="store_true",
                        help="summaries only (no NumPy time series)")
    args = parser.parse_args()
    timeseries = not args.no_timeseries
    runs = args.runs
    counts = [int(n) for n in args.threads.split(",")]

    def sequential():
        return [case(i, runs, timeseries) for i in range(runs)]

    def threaded(n):
        with ThreadPoolExecutor(max_workers=n) as pool:
            return list(pool.map(lambda i: case(i, runs, timeseries), range(runs)))

    sequential()  # warm-up
    reference = None
    seq_times = []
    seq_cpu = []
    for _ in range(args.repeat):
        dt, cpu, out = timed(sequential)
        seq_times.append(dt)
        seq_cpu.append(cpu / dt)
        reference = [r.summary for r in out]
    t_seq = statistics.median(seq_times)
    print("wavebuoy {} | {} runs of Table 1 (60 s, adaptive), time series {} | {} cores | "
          "median of {}".format(wavebuoy.__version__, runs, "on" if timeseries else "off",
                                os.cpu_count(), args.repeat))
    print("  {:<22} {:>9.3f} s  {:>7.3f} ms/run  {:>14}  CPU/wall {:.2f}".format(
        "sequential", t_seq, 1e3 * t_seq / runs, "", statistics.median(seq_cpu)))
    for n in counts:
        times, cpus = [], []
        for _ in range(args.repeat):
            dt, cpu, out = timed(lambda: threaded(n))
            times.append(dt)
            cpus.append(cpu / dt)
            assert [r.summary for r in out] == reference, "threaded results differ"
        t = statistics.median(times)
        print("  {:<22} {:>9.3f} s  {:>7.3f} ms/run  speed-up {:.2f}x  CPU/wall {:.2f}".format(
            "ThreadPoolExecutor({})".format(n), t, 1e3 * t / runs, t_seq / t,
            statistics.median(cpus)))


if __name__ == "__main__":
    main()
