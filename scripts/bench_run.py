#!/usr/bin/env python3
"""Runs commands as fresh processes; prints medians of CPU time, wall time, peak RSS, page faults.

Used by scripts/bench.sh goals. On a machine shared with other jobs wall time measures the load
more than the program, so the main figure is the CPU time of the process and its children
(`perf stat -e task-clock`, a software counter that works where hardware counters do not);
wall time is printed beside it. Peak resident set and minor page faults come from GNU time
(/usr/bin/time -f "%M %R"), in a separate run: ru_maxrss of a child spawned from Python would
count Python's ~14 MiB (the memory before exec is part of the high-water mark). Commands given
together run in alternation (paired runs: A B A B ...), so a change of load hits them alike;
`--diff` adds the median of the paired differences B - A of the CPU time (the cost of what B
does beyond A). Without perf, CPU time is the wall time.

Usage: bench_run.py [--reps N] [--diff] [--stdout FILE] -- CMD_A [--- CMD_B ...]
Output, one line per command: "cmdI cpu_ms wall_ms rss_MiB minflt" (medians), then with --diff
"diff cpu_ms".
"""
import os
import shutil
import statistics
import sys
import time

PERF = shutil.which("perf")
STATS = "/tmp/bench_run.%d.stats" % os.getpid()


def spawn(argv, stdout_path):
    fd = os.open(stdout_path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
    null = os.open(os.devnull, os.O_WRONLY)
    acts = [(os.POSIX_SPAWN_DUP2, fd, 1), (os.POSIX_SPAWN_DUP2, null, 2)]
    t0 = time.perf_counter()
    pid = os.posix_spawnp(argv[0], argv, os.environ, file_actions=acts)
    _, status = os.waitpid(pid, 0)
    t1 = time.perf_counter()
    os.close(fd)
    os.close(null)
    if os.waitstatus_to_exitcode(status) not in (0, 1):
        sys.exit("bench_run: %s exited with %d" % (" ".join(argv), os.waitstatus_to_exitcode(status)))
    with open(STATS) as f:
        text = f.read()
    os.unlink(STATS)
    return (t1 - t0) * 1e3, text


def cpu_ms(argv, out):
    """(CPU ms, wall ms) of one run."""
    if not PERF:
        wall, _ = spawn(["/usr/bin/time", "-o", STATS, "-f", ""] + argv, out)
        return wall, wall
    wall, text = spawn([PERF, "stat", "-x", ",", "-e", "task-clock", "-o", STATS, "--"] + argv, out)
    for line in text.splitlines():
        if "task-clock" in line:
            return float(line.split(",")[0]), wall
    sys.exit("bench_run: perf stat gave no task-clock:\n" + text)


def rss(argv, out):
    """(peak RSS MiB, minor faults) of one run."""
    _, text = spawn(["/usr/bin/time", "-f", "%M %R", "-o", STATS] + argv, out)
    last = text.strip().split("\n")[-1].split()  # "Command exited with non-zero status" may come first
    return int(last[0]) / 1024.0, int(last[1])


def main():
    args = sys.argv[1:]
    reps, diff, out = 9, False, os.devnull
    while args and args[0] != "--":
        if args[0] == "--reps":
            reps, args = int(args[1]), args[2:]
        elif args[0] == "--diff":
            diff, args = True, args[1:]
        elif args[0] == "--stdout":
            out, args = args[1], args[2:]
        else:
            sys.exit(__doc__)
    cmds, cur = [], []
    for a in args[1:]:
        if a == "---":
            cmds.append(cur)
            cur = []
        else:
            cur.append(a)
    cmds.append(cur)
    for c in cmds:  # warm the page cache and the dynamic loader's files
        cpu_ms(c, out)
    times = [[] for _ in cmds]
    mems = [[] for _ in cmds]
    for r in range(reps):
        for i, c in enumerate(cmds):
            times[i].append(cpu_ms(c, out))
            if r < 3:
                mems[i].append(rss(c, out))
    for i in range(len(cmds)):
        print("cmd%d %.3f %.3f %.1f %d" % (i, statistics.median(t[0] for t in times[i]),
                                           statistics.median(t[1] for t in times[i]),
                                           statistics.median(m[0] for m in mems[i]),
                                           statistics.median(m[1] for m in mems[i])))
    if diff and len(cmds) == 2:
        print("diff %.3f" % statistics.median(b[0] - a[0] for a, b in zip(times[0], times[1])))


if __name__ == "__main__":
    main()
