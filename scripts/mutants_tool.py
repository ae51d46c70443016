#!/usr/bin/env python3
"""Helper of scripts/mutants.sh: parses the mutant list, syncs the scratch copy, plants and
restores one mutant (fixed-string replacement), prints the final table. See docs/testing.md."""
import os
import sys


def parse_list(path):
    """The mutants of a list file as (number, file, pattern, replacement, why); raises ValueError."""
    mutants = []
    with open(path, encoding="utf-8") as f:
        for line_number, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            fields = line.split("\t", 3)
            if len(fields) != 4 or not all(x.strip() for x in fields):
                raise ValueError(f"{path}:{line_number}: expected 4 non-empty TAB-separated fields "
                                 "(file, pattern, replacement, why)")
            file, pattern, replacement, why = fields
            if pattern == replacement:
                raise ValueError(f"{path}:{line_number}: the replacement equals the pattern")
            mutants.append((len(mutants) + 1, file, pattern, replacement, why))
    if not mutants:
        raise ValueError(f"{path}: no mutants")
    return mutants


def selection(mutants, only):
    if not only:
        return mutants
    wanted = set()
    for part in only.split(","):
        lo, _, hi = part.partition("-")
        lo, hi = int(lo), int(hi or lo)
        if not 1 <= lo <= hi <= len(mutants):
            raise ValueError(f"--only {part}: the list has mutants 1..{len(mutants)}")
        wanted.update(range(lo, hi + 1))
    return [m for m in mutants if m[0] in wanted]


def write_fresh(path, data, mode=None):
    """Writes data to path (new mtime, so make rebuilds what depends on it)."""
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "wb") as f:
        f.write(data)
    if mode is not None:
        os.chmod(path, mode)


def sync(root, src):
    """Copies the NUL-separated tracked paths on stdin from root to src, writing only files whose
    content differs (an unchanged file keeps its mtime, so the next build stays incremental)."""
    copied = 0
    for rel in filter(None, sys.stdin.buffer.read().decode().split("\0")):
        a, b = os.path.join(root, rel), os.path.join(src, rel)
        if os.path.islink(a):
            target = os.readlink(a)
            if not (os.path.islink(b) and os.readlink(b) == target):
                if os.path.lexists(b):
                    os.remove(b)
                os.makedirs(os.path.dirname(b), exist_ok=True)
                os.symlink(target, b)
                copied += 1
            continue
        if not os.path.isfile(a):
            continue  # deleted in the working tree, or a submodule
        with open(a, "rb") as f:
            data = f.read()
        if os.path.isfile(b) and not os.path.islink(b):
            with open(b, "rb") as f:
                if f.read() == data:
                    continue
        write_fresh(b, data, os.stat(a).st_mode & 0o777)
        copied += 1
    print(f"mutants: {copied} files copied or updated")


def apply(list_path, number, scratch):
    """Plants mutant number; exit status 1 (stale) unless its pattern occurs exactly once."""
    _, file, pattern, replacement, _ = parse_list(list_path)[number - 1]
    path = os.path.join(scratch, "src", file)
    if not os.path.isfile(path):
        print(f"mutants: mutant {number}: no file {file}", file=sys.stderr)
        return 1
    with open(path, "rb") as f:
        data = f.read()
    count = data.count(pattern.encode())
    if count != 1:
        print(f"mutants: mutant {number}: pattern occurs {count} times in {file}", file=sys.stderr)
        return 1
    backup = os.path.join(scratch, "backup", file)
    write_fresh(backup, data)
    write_fresh(path, data.replace(pattern.encode(), replacement.encode()))
    return 0


def restore(scratch, file):
    backup = os.path.join(scratch, "backup", file)
    with open(backup, "rb") as f:
        write_fresh(os.path.join(scratch, "src", file), f.read())
    os.remove(backup)
    return 0


def report(results_path):
    rows = []
    with open(results_path, encoding="utf-8") as f:
        for line in f:
            number, file, outcome, killer, seconds = line.rstrip("\n").split("\t")
            rows.append((number, file, outcome, killer, seconds))
    width = max([len("file")] + [len(r[1]) for r in rows])
    print()
    print(f"{'#':>3}  {'file':<{width}}  {'outcome':<12}  {'s':>5}  killing test")
    for number, file, outcome, killer, seconds in rows:
        print(f"{number:>3}  {file:<{width}}  {outcome:<12}  {seconds:>5}  {killer}")
    count = {k: sum(r[2] == k for r in rows) for k in ("killed", "survived", "build-failed", "stale")}
    scored = len(rows) - count["stale"]
    print()
    print(", ".join(f"{v} {k}" for k, v in count.items()) + f" of {len(rows)}")
    if scored:
        print(f"mutation score: {count['killed']}/{scored} = {100.0 * count['killed'] / scored:.0f} %"
              " (killed / (total - stale))")
    else:
        print("mutation score: undefined (every mutant is stale)")
    return 0


def main(argv):
    command = argv[1]
    try:
        if command == "check":
            selection(parse_list(argv[2]), argv[3])
            return 0
        if command == "select":
            for number, file, *_ in selection(parse_list(argv[2]), argv[3]):
                print(f"{number}\t{file}")
            return 0
    except ValueError as e:
        print(f"mutants: {e}", file=sys.stderr)
        return 2
    if command == "sync":
        sync(argv[2], argv[3])
        return 0
    if command == "apply":
        return apply(argv[2], int(argv[3]), argv[4])
    if command == "restore":
        return restore(argv[2], argv[3])
    if command == "report":
        return report(argv[2])
    print(f"mutants_tool: unknown command {command}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
