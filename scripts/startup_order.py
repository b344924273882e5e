#!/usr/bin/env python3
"""Writes cmake/startup_order.txt: the functions a twistfit process runs at start-up and in the
small commands, in that order, for the linker to lay out together (start-up, issue 14; lld's
--symbol-ordering-file, apps/twistfit/CMakeLists.txt).

Every page of code that a run touches is a page fault (the kernel maps 16 pages around each);
in link order the start-up code of libc, libstdc++, CLI11 and twistfit is spread over the 12 MB
of text; so is every page of data that a run writes (no fault-around for those). The functions
come from callgrind (valgrind) runs of the built binary: `--version` first, then `help`,
`predict`, `inspect`, `convert` and `fit` of the bundled examples, each function once, in the
order the runs first name it; then the variables (data, bss, read-only data) that the first
three runs read or write, from valgrind's lackey memory trace, mapped to the symbols that hold
them. Names are the linker's (mangled); a constructor or
destructor is listed under both of its ABI names (C1/C2, D1/D2: callgrind names one, the object
file may define the other). A name that no longer exists is skipped by the linker
(--no-warn-symbol-ordering), so a stale list costs speed, never correctness: regenerate it after
large changes with

    scripts/startup_order.py build/apps/twistfit/twistfit > cmake/startup_order.txt
"""
import bisect
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
EX = os.path.join(ROOT, "data", "examples")
RUNS = [
    ["--version"],
    ["help"],
    ["predict", "--help"],
    ["predict", "--mu", "0.3", "--G", "3MPa", "--P", "20N", "--a", "5mm", "--beta", "0:0.01:100"],
    ["inspect", os.path.join(EX, "apple_pair_slow.txt")],
    ["convert", os.path.join(EX, "apple_pair_slow.txt")],
    ["fit", os.path.join(EX, "apple_pair_slow.txt"), "--a", "5mm"],
]


def functions(callgrind_out):
    """Function names of a callgrind profile in the order the file first names them."""
    names, order = {}, []
    with open(callgrind_out) as f:
        for line in f:
            m = re.match(r"^c?fn=\((\d+)\)(?: (.*))?$", line.rstrip("\n"))
            if not m:
                continue
            if m.group(2):
                names[m.group(1)] = re.sub(r"'\d+$", "", m.group(2))  # callgrind's recursion depth
                order.append(names[m.group(1)])
    return order


def abi_twins(name):
    """A constructor's or destructor's other ABI name (complete/base object), if any."""
    m = re.search(r"([CD])([12])(?=E|I|\.)", name)
    if not m:
        return []
    return [name[: m.start(2)] + ("2" if m.group(2) == "1" else "1") + name[m.end(2):]]


def objects(binary):
    """(sorted starts, [(start, end, name)]) of the defined data symbols of `binary` (nm)."""
    syms = []
    nm = subprocess.run(["nm", "-n", "-S", "--defined-only", binary], capture_output=True, text=True, check=True)
    for line in nm.stdout.splitlines():
        p = line.split()
        if len(p) == 4 and p[2] in "dDbBrRvV":
            start = int(p[0], 16)
            syms.append((start, start + int(p[1], 16), p[3]))
    return [s[0] for s in syms], syms


def variables(lackey_log, starts, syms):
    """Names of the data symbols that a lackey trace loads, stores or modifies, in first-touch order."""
    seen, order = set(), []
    with open(lackey_log) as f:
        for line in f:
            if line[:2] not in (" L", " S", " M"):
                continue
            a = int(line[3:].split(",")[0], 16)
            i = bisect.bisect_right(starts, a) - 1
            if i >= 0 and syms[i][0] <= a < syms[i][1] and syms[i][2] not in seen:
                seen.add(syms[i][2])
                order.append(syms[i][2])
    return order


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    binary = os.path.abspath(sys.argv[1])
    seen, out = set(), []
    with tempfile.TemporaryDirectory() as tmp:
        for i, args in enumerate(RUNS):
            prof = os.path.join(tmp, "cg.%d" % i)
            subprocess.run(["valgrind", "--tool=callgrind", "--demangle=no", "--callgrind-out-file=" + prof, binary] + args,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False, cwd=tmp)
            for name in functions(prof):
                if name.startswith("0x") or name.startswith("(") or " " in name:
                    continue
                for n in [name] + abi_twins(name):
                    if n not in seen:
                        seen.add(n)
                        out.append(n)
        starts, syms = objects(binary)
        for i, args in enumerate(RUNS[:3]):
            log = os.path.join(tmp, "lk.%d" % i)
            subprocess.run(["valgrind", "--tool=lackey", "--trace-mem=yes", "--log-file=" + log, binary] + args,
                           stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False, cwd=tmp)
            for n in variables(log, starts, syms):
                if n not in seen:
                    seen.add(n)
                    out.append(n)
    sys.stdout.write("".join(n + "\n" for n in out))


if __name__ == "__main__":
    main()
