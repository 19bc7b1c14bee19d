#!/usr/bin/env python3
"""Checks README.md's command list against the hairvk binary's --help.

The parser (host/cmd/cli.cpp) is the one source of the usage; README's
"## Commands" block repeats it for readers and must not drift: every command
`hairvk --help` lists (and their subcommands, such as `bench trace`) has an
entry there, starting `hairvk COMMAND`, that names each of its options (one
name of each, -o or --outfile), and names no option the command lacks; no
entry names a command that does not exist. `hairvk --version` counts as the
entry of the program's own options.

usage: tools/check_cli_usage.py HAIRVK README.md
       tools/check_cli_usage.py --self-test HAIRVK README.md
--self-test plants drift in a copy of README (an option dropped, one made up,
a command's entry removed, a command made up) and fails unless each is found.
"""
import re
import subprocess
import sys

HELP_NAMES = {"-h", "--help"}
# A long option may start with a digit (convert --16bit); a short one not (-1 is a number).
OPTION = re.compile(r"(?<![\w.-])(--[A-Za-z0-9][\w-]*|-[A-Za-z][\w-]*)")


def help_text(hairvk, path):
    run = subprocess.run([hairvk, *path, "--help"], capture_output=True, text=True, timeout=60)
    if run.returncode != 0:
        sys.exit(f"check_cli_usage: hairvk {' '.join(path + ['--help'])} exited {run.returncode}: {run.stderr}")
    return run.stdout


def section(text, heading):
    """The indented lines under `heading:` up to the next blank line."""
    lines, inside = [], False
    for line in text.splitlines():
        if line == heading + ":":
            inside = True
        elif inside and not line.strip():
            break
        elif inside:
            lines.append(line)
    return lines


def commands_from_help(hairvk):
    """{command path: [set of an option's names, ...]} for every command, the program's own under ()."""
    found = {}
    pending = [()]
    while pending:
        path = pending.pop()
        text = help_text(hairvk, list(path))
        options = []
        for line in section(text, "Options"):
            if not line.lstrip().startswith("-"):
                continue  # a description wrapped onto its own line
            names = set(line.split()[0].split(","))
            if not names & HELP_NAMES:
                options.append(names)
        subcommands = [line.split()[0] for line in section(text, "Commands")]
        if not subcommands or options:
            found[path] = options
        pending.extend(path + (name,) for name in subcommands)
    return found


def readme_entries(readme_text):
    """{command path: set of option names} from the first code block after '## Commands'."""
    start = readme_text.index("## Commands")
    block = readme_text[readme_text.index("```", start) + 3:]
    block = block[block.index("\n") + 1:block.index("```")]
    entries, current = {}, None
    for line in block.splitlines():
        if line.startswith("hairvk"):
            words = line.split()[1:]
            path = ()  # the leading lower-case words: the command's names
            for word in words:
                if not re.fullmatch(r"[a-z]+", word):
                    break
                path += (word,)
            current = entries.setdefault(path, set())
            current.update(OPTION.findall(" ".join(words[len(path):])))
        elif line.startswith(" ") and current is not None:
            current.update(OPTION.findall(line))
        else:
            current = None
    return entries


def problems(hairvk_commands, readme):
    found = []
    entries = readme_entries(readme)
    for path, options in sorted(hairvk_commands.items()):
        name = " ".join(("hairvk",) + path)
        if path not in entries:
            found.append(f"README has no entry for '{name}'")
            continue
        listed = entries[path]
        for names in options:
            if not names & listed:
                found.append(f"README's '{name}' lacks {'/'.join(sorted(names))}")
        known = set().union(*options) if options else set()
        for option in sorted(listed - known):
            found.append(f"README's '{name}' names {option}, which '{name} --help' does not list")
    for path in sorted(set(entries) - set(hairvk_commands)):
        found.append(f"README has an entry for 'hairvk {' '.join(path)}', which hairvk --help does not list")
    return found


def self_test(hairvk_commands, readme):
    render_line = next(line for line in readme.splitlines() if line.startswith("hairvk render "))
    merge_line = next(line for line in readme.splitlines() if line.startswith("hairvk merge "))
    devices_line = next(line for line in readme.splitlines() if line.startswith("hairvk devices"))
    plants = [
        ("an option dropped", readme.replace(render_line, render_line.replace("[--seed S]", "")),
         "README's 'hairvk render' lacks --seed"),
        ("an option made up", readme.replace(merge_line, merge_line + " [--bogus]"),
         "README's 'hairvk merge' names --bogus"),
        ("an entry removed", readme.replace(devices_line + "\n", ""), "README has no entry for 'hairvk devices'"),
        ("a command made up", readme.replace(devices_line, devices_line + "\nhairvk teleport [--fast]"),
         "README has an entry for 'hairvk teleport'"),
    ]
    if problems(hairvk_commands, readme):
        sys.exit("check_cli_usage --self-test: README drifts already:\n" + "\n".join(problems(hairvk_commands, readme)))
    failed = False
    for what, planted, expected in plants:
        reported = problems(hairvk_commands, planted)
        if not any(expected in p for p in reported):
            print(f"not found: {what} (expected '{expected}', got {reported})")
            failed = True
        else:
            print(f"found: {what}: {[p for p in reported if expected in p][0]}")
    sys.exit(1 if failed else 0)


def main():
    args = sys.argv[1:]
    testing = args[:1] == ["--self-test"]
    if testing:
        args = args[1:]
    if len(args) != 2:
        sys.exit(__doc__)
    hairvk, readme_path = args
    with open(readme_path, encoding="utf-8") as f:
        readme = f.read()
    hairvk_commands = commands_from_help(hairvk)
    if testing:
        self_test(hairvk_commands, readme)
    found = problems(hairvk_commands, readme)
    for p in found:
        print(p)
    if found:
        print(f"{len(found)} difference(s) between {readme_path}'s command list and hairvk --help")
        sys.exit(1)
    print(f"{readme_path}: the command list matches --help for {len(hairvk_commands)} commands")


if __name__ == "__main__":
    main()
