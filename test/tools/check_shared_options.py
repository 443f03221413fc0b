"""Every option the dss subcommands share (app/tools/shared_options.hpp) reads the same in each.

Runs `dss --help` for the list of subcommands, then `dss <cmd> --help` for each, and compares the
help entry of every shared option across the subcommands that take it: its type and range, its
default and its description must be identical (the option's other names, what it excludes and
whether it is required may differ). Every command shows the same default, except where the value
has none: --site (another spelling of the site options) and the site of `dss calibrate` (a
surveyed site, required), listed in NO_DEFAULT. Also: a subcommand taking part of the site takes --lat-deg,
--lon-deg and --site, and one taking one noise option takes both.
Usage: check_shared_options.py DSS   (exit 1 naming each disagreement)
"""
import re
import subprocess
import sys

SHARED = ["--lat-deg", "--lon-deg", "--h-m", "--site", "--sigma-star-arcsec", "--sigma-incl-arcsec",
          "--seed", "--body", "--epoch"]
NO_DEFAULT = {("calibrate", "--lat-deg"), ("calibrate", "--lon-deg"), ("calibrate", "--h-m")} | {
    (cmd, "--site") for cmd in ("calibrate", "deflection", "hil", "montecarlo", "record-frame", "simulate")}
TOGETHER = [("--lat-deg", "--lon-deg", "--site"), ("--sigma-star-arcsec", "--sigma-incl-arcsec")]


def run(dss, *args):
    p = subprocess.run([dss, *args], capture_output=True, text=True, timeout=60)
    if p.returncode != 0:
        sys.exit(f"check_shared_options: dss {' '.join(args)} exited {p.returncode}: {p.stderr}")
    return p.stdout


def subcommands(dss):
    text = run(dss, "--help")
    listing = text.split("commands:", 1)[1].split("exit status", 1)[0]
    return [m.group(1) for m in re.finditer(r"^  (\S+)\s", listing, re.M)]


def option_entries(help_text):
    """{long name: the entry's text after its names, whitespace normalised} of one --help."""
    entries, current = {}, None
    for line in help_text.split("Options:", 1)[-1].splitlines():
        m = re.match(r"^  (-[^\s]+)(.*)$", line)
        if m:
            current = [n for n in m.group(1).split(",") if n.startswith("--")]
            for name in current:
                entries[name] = m.group(2)
        elif current and line.startswith("   "):
            for name in current:
                entries[name] += " " + line.strip()
        else:
            current = None
    return {name: normalise(text) for name, text in entries.items()}


def normalise(text):
    """Drops what may differ between subcommands: REQUIRED and the Excludes/Needs lists."""
    tokens = text.split()
    kept, skipping = [], False
    for token in tokens:
        if token in ("Excludes:", "Needs:"):
            skipping = True
            continue
        if skipping and token.startswith("-"):
            continue
        skipping = False
        if token != "REQUIRED":
            kept.append(token)
    return " ".join(kept)


def split_default(text):
    """CLI11 prints 'TYPE[:RANGE]=DEFAULT description': returns (text without =DEFAULT, DEFAULT or
    None). The default is glued to the type or range, so it is in one of the first tokens."""
    tokens = text.split()
    for i, token in enumerate(tokens[:6]):
        before, eq, after = token.partition("=")
        if eq and before and after:
            tokens[i] = before
            return " ".join(tokens), after
    return text, None


def main():
    dss = sys.argv[1]
    helps = {cmd: option_entries(run(dss, cmd, "--help")) for cmd in subcommands(dss)}
    failures = []
    for option in SHARED:
        seen = {cmd: entries[option] for cmd, entries in helps.items() if option in entries}
        if len(seen) < 2:
            failures.append(f"{option}: in {len(seen)} subcommand(s) only, nothing to compare")
            continue
        variants, defaults = {}, {}
        for cmd, text in seen.items():
            described, default = split_default(text)
            variants.setdefault(described, []).append(cmd)
            if default is not None:
                defaults.setdefault(default, []).append(cmd)
            elif (cmd, option) not in NO_DEFAULT:
                failures.append(f"{option}: dss {cmd} shows no default")
            if default is not None and (cmd, option) in NO_DEFAULT:
                failures.append(f"{option}: dss {cmd} shows a default for a required value")
        if len(defaults) > 1:
            failures.append(f"{option} has different defaults: " + "; ".join(
                f"{', '.join(cmds)}: {d}" for d, cmds in defaults.items()))
        if len(variants) > 1:
            failures.append(f"{option} differs between subcommands:\n" + "\n".join(
                f"    {', '.join(cmds)}: {text}" for text, cmds in variants.items()))
        else:
            print(f"ok: {option} alike in {len(seen)} subcommands: {', '.join(seen)}")
    for group in TOGETHER:
        for cmd, entries in helps.items():
            have = [o for o in group if o in entries]
            if have and len(have) != len(group):
                failures.append(f"dss {cmd} takes {', '.join(have)} but not "
                                f"{', '.join(o for o in group if o not in entries)}")
    for f in failures:
        print("FAIL: " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
