#!/usr/bin/env python3
"""Keeps the example answers in README.md and docs/guide.md those of this build.

Each ```console block of those files shows `$ curl … localhost:8080/<path> … -d '<body>'` commands
and their answers, often trimmed with "…". This script posts every such request to a running
service and rewrites, in the answer shown, each number of ten or more significant digits with the
service's number in the same place: in JSON by its key (searched forward through the real
answer, so a trimmed answer still lines up), in CSV by its column's name and its row. Short
numbers (inputs, counts, four-decimal verdicts) are left as written. With --check it changes
nothing and exits 1 if any number is stale.

    double-support serve --bind 127.0.0.1:8080 &
    python3 docs/refresh_examples.py [--check] [--url http://127.0.0.1:8080] [FILE ...]
"""

from __future__ import annotations

import argparse
import re
import sys
import urllib.error
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
FILES = [ROOT / "README.md", ROOT / "docs" / "guide.md"]
NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")
LONG = 10


def significant(token: str) -> int:
    digits = re.sub(r"[eE].*$", "", token).replace("-", "").replace(".", "").lstrip("0")
    return len(digits)


def commands(block: list[str]) -> list[tuple[int, str, int]]:
    """(first line, the command joined over its continuation lines, last line) of each `$`."""
    out = []
    i = 0
    while i < len(block):
        if block[i].startswith("$ "):
            start, text = i, block[i][2:]
            while text.rstrip().endswith("\\") and i + 1 < len(block):
                i += 1
                text = text.rstrip()[:-1] + " " + block[i].strip()
            if "'" in text and text.count("'") % 2 == 1:  # a body over several lines
                while i + 1 < len(block) and text.count("'") % 2 == 1:
                    i += 1
                    text += " " + block[i].strip()
            out.append((start, text, i))
        i += 1
    return out


def request_of(command: str) -> tuple[str, str, str] | None:
    """(path, accept, body) of a plain curl POST to the service, else None."""
    if not command.startswith("curl ") or "localhost:8080/" not in command or " -d '" not in command:
        return None
    if "|" in command or "-o " in command or "-si" in command or "…" in command:
        return None
    path = re.search(r"localhost:8080(/[\w-]+)", command).group(1)
    accept = re.search(r"-H 'accept: ([^']+)'", command)
    body = re.search(r"-d '(.*?)'", command, re.S).group(1)
    return path, accept.group(1) if accept else "application/json", body


def fetch(url: str, path: str, accept: str, body: str) -> str:
    req = urllib.request.Request(
        url + path,
        data=body.encode(),
        headers={"content-type": "application/json", "accept": accept},
    )
    try:
        with urllib.request.urlopen(req) as response:
            return response.read().decode()
    except urllib.error.HTTPError as e:
        return e.read().decode()


def refresh_json(shown: str, real: str, stale: list[str]) -> str:
    """`shown` with each long number after `"key":` (or in its array) taken from `real`."""
    out, cursor, last = [], 0, 0
    pattern = re.compile(r'"([\w.]+)":\s*(\[?)\s*')
    for m in pattern.finditer(shown):
        key, value_start = m.group(1), m.end()
        # An array of numbers (not of objects or strings).
        array = bool(m.group(2)) and NUMBER.match(shown, value_start) is not None
        # The shown value: a number, or an array of numbers.
        if array:
            end = shown.find("]", value_start)
            end = len(shown) if end < 0 else end
        else:
            n = NUMBER.match(shown, value_start)
            if not n:
                found = real.find(f'"{key}":', cursor)
                if found >= 0:
                    cursor = found + len(key) + 3
                continue
            end = n.end()
        values = list(NUMBER.finditer(shown, value_start, end)) if array else [n]
        found = real.find(f'"{key}":', cursor)
        if found < 0:
            continue
        cursor = found + len(key) + 3
        if array:
            cursor = real.find("[", cursor - 1) + 1
        real_values = []
        if array:
            close = real.find("]", cursor)
            real_values = NUMBER.findall(real[cursor:close])
        else:
            r = NUMBER.match(real, cursor)
            real_values = [r.group(0)] if r else []
        for k, v in enumerate(values):
            if k >= len(real_values):
                continue
            out.append(shown[last : v.start()])
            out.append(real_values[k])
            if real_values[k] != v.group(0):
                stale.append(f"{key}: {v.group(0)} -> {real_values[k]}")
            last = v.end()
    out.append(shown[last:])
    return "".join(out)


def refresh_csv(lines: list[str], real: str, stale: list[str]) -> list[str]:
    real_rows = [r.split(",") for r in real.splitlines() if r and not r.startswith("#")]
    header = real_rows[0]
    shown_header = lines[0].split(",")
    out = [lines[0]]
    columns = [header.index(n) if n in header else None for n in shown_header]
    cursor = 1
    for j, line in enumerate(lines[1:]):
        fields = line.split(",")
        # The real row this one shows: the first from the cursor that agrees on every short
        # field (a trimmed table may skip rows, as a portrait's shows a trajectory's last).
        def agrees(row: list[str]) -> bool:
            return all(
                c is None or c >= len(row) or significant(f) >= LONG or row[c] == f
                for f, c in zip(fields, columns)
                if f != "…"
            )
        match = next((k for k in range(cursor, len(real_rows)) if agrees(real_rows[k])), None)
        if match is None:
            out.append(line)
            continue
        cursor = match + 1
        row = real_rows[match]
        for i, f in enumerate(fields):
            if i < len(shown_header) and shown_header[i] in header and NUMBER.fullmatch(f):
                new = row[header.index(shown_header[i])]
                if significant(f) >= LONG and new != f:
                    stale.append(f"{shown_header[i]}[{j}]: {f} -> {new}")
                    fields[i] = new
        out.append(",".join(fields))
    return out


def refresh(text: str, url: str, stale: list[str]) -> str:
    lines = text.split("\n")
    i = 0
    while i < len(lines):
        if lines[i].strip() != "```console":
            i += 1
            continue
        end = lines.index("```", i + 1)
        block = lines[i + 1 : end]
        cmds = commands(block)
        # A command whose answer is the ```json block right after this one.
        after = end + 1
        while after < len(lines) and not lines[after].strip():
            after += 1
        if cmds and cmds[-1][2] == len(block) - 1 and after < len(lines) and lines[after].strip() == "```json":
            json_end = lines.index("```", after + 1)
            req = request_of(cmds[-1][1])
            if req is not None:
                shown = "\n".join(lines[after + 1 : json_end])
                lines[after + 1 : json_end] = refresh_json(shown, fetch(url, *req), stale).split("\n")
        for k, (_, command, last) in enumerate(cmds):
            answer_end = cmds[k + 1][0] if k + 1 < len(cmds) else len(block)
            shown = block[last + 1 : answer_end]
            while shown and not shown[-1].strip():
                shown.pop()
            req = request_of(command)
            if req is None or not shown:
                continue
            real = fetch(url, *req)
            if shown[0].startswith("{"):
                new = refresh_json("\n".join(shown), real, stale).split("\n")
            elif "," in shown[0] and not shown[0].startswith(("HTTP", "[")):
                new = refresh_csv(shown, real, stale)
            else:
                continue
            block[last + 1 : last + 1 + len(new)] = new
        lines[i + 1 : end] = block
        i = end + 1
    return "\n".join(lines)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true", help="change nothing; exit 1 if stale")
    parser.add_argument("--url", default="http://127.0.0.1:8080")
    parser.add_argument("files", nargs="*", type=Path)
    args = parser.parse_args()
    stale_files = 0
    for path in args.files or FILES:
        stale: list[str] = []
        text = path.read_text()
        new = refresh(text, args.url.rstrip("/"), stale)
        for s in stale:
            print(f"{path.name}: {s}")
        if stale:
            stale_files += 1
            if not args.check:
                path.write_text(new)
    if args.check and stale_files:
        print("stale example numbers: run python3 docs/refresh_examples.py", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
