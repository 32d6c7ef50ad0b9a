"""Reads deploy/Dockerfile and the root .dockerignore the way Docker does, for the deploy tests.

parse(path) -> [Stage]: the stages in order, each with its base image, its name (`AS name`) and
its instructions as (KEYWORD, arguments) with continuation lines joined and comments dropped.
"""
import json
import re
import shlex


class Stage:
    def __init__(self, base, name):
        self.base = base
        self.name = name
        self.instructions = []

    def all(self, keyword):
        return [args for key, args in self.instructions if key == keyword]

    def last(self, keyword, default=None):
        found = self.all(keyword)
        return found[-1] if found else default

    def run_text(self):
        return "\n".join(self.all("RUN"))

    def arg_default(self, name):
        for args in self.all("ARG"):
            key, _, value = args.partition("=")
            if key.strip() == name:
                return value.strip().strip('"')
        return None


def parse(path):
    logical, current = [], ""
    for raw in open(path):
        line = raw.rstrip("\n")
        if not current and (not line.strip() or line.lstrip().startswith("#")):
            continue
        if current and line.lstrip().startswith("#"):
            continue  # a comment line inside a continued instruction
        if line.rstrip().endswith("\\"):
            current += line.rstrip()[:-1] + " "
            continue
        logical.append(current + line)
        current = ""
    stages = []
    for line in logical:
        keyword, _, args = line.strip().partition(" ")
        keyword, args = keyword.upper(), re.sub(r"\s+", " ", args.strip())
        if keyword == "FROM":
            words = args.split()
            name = words[2] if len(words) >= 3 and words[1].upper() == "AS" else None
            stages.append(Stage(words[0], name))
        elif stages:
            stages[-1].instructions.append((keyword, args))
    return stages


def exec_form(args):
    """ENTRYPOINT/CMD arguments: the JSON list of the exec form, else the shell words."""
    return json.loads(args) if args.startswith("[") else shlex.split(args)


def copies(stage):
    """COPY instructions as (from_stage or None, [sources], destination)."""
    result = []
    for args in stage.all("COPY"):
        if args.startswith("["):
            words = json.loads(args)
        else:
            words = shlex.split(args)
        source_stage = None
        while words and words[0].startswith("--"):
            flag = words.pop(0)
            if flag.startswith("--from="):
                source_stage = flag[len("--from="):]
        result.append((source_stage, words[:-1], words[-1]))
    return result


def apt_installed(stage):
    """The package names (and ${VAR} words) of the stage's `apt-get install` commands."""
    packages = []
    for command in stage.run_text().split("&&"):
        words = command.split()
        if "apt-get" in words and "install" in words:
            for word in words[words.index("install") + 1:]:
                if not word.startswith("-"):
                    packages.append(word)
    return packages


def dockerignore_patterns(path):
    return [line.strip() for line in open(path)
            if line.strip() and not line.strip().startswith("#")]


def _pattern_regex(pattern):
    """Docker's .dockerignore syntax (Go's filepath.Match plus `**`) as a regular expression."""
    pattern = pattern.strip("/")
    out, i = "", 0
    while i < len(pattern):
        if pattern.startswith("**/", i):
            out, i = out + "(?:.*/)?", i + 3
        elif pattern.startswith("**", i):
            out, i = out + ".*", i + 2
        elif pattern[i] == "*":
            out, i = out + "[^/]*", i + 1
        elif pattern[i] == "?":
            out, i = out + "[^/]", i + 1
        else:
            out, i = out + re.escape(pattern[i]), i + 1
    return re.compile(out + "$")


def ignored(patterns, path):
    """Whether the build context leaves out `path` (relative, '/'-separated): the last matching
    pattern decides (a leading ! re-includes), and a path is left out with its folder."""
    parts = path.strip("/").split("/")
    prefixes = ["/".join(parts[:n]) for n in range(1, len(parts) + 1)]
    excluded = False
    for pattern in patterns:
        negate = pattern.startswith("!")
        regex = _pattern_regex(pattern[1:] if negate else pattern)
        if any(regex.match(p) for p in prefixes):
            excluded = not negate
    return excluded
