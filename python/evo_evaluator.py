"""evo_evaluator: write an evo evaluator in Python (the job's problem ``external``).

An evo worker starts your program once and talks to it over stdin/stdout, one JSON object
per line (docs/external-evaluators.md)::

    evo writes:   {"id": 17, "genome": [0.1, -2.0, ...], "seed": 123}
    you answer:   {"id": 17, "fitness": 1.25, "measures": {"distance": 3.2}}
             or:  {"id": 17, "error": "why"}

Replies go in request order. Non-finite fitness (and measures) are written as the strings
"NaN", "Infinity" and "-Infinity". evo may write several requests before it reads a reply.

Usage::

    from evo_evaluator import serve

    def fitness(genome, seed):
        return sum(x * x for x in genome)          # or (value, {"name": measure})

    if __name__ == "__main__":
        serve(fitness)

evo puts the folder of this module on the program's PYTHONPATH. Only the standard library
is used. While your function runs, ``sys.stdout`` is redirected to stderr, so ``print()``
cannot corrupt the protocol (evo logs stderr lines as warnings, rate-limited).
"""

import json
import math
import os
import select
import sys
import traceback

__all__ = ["serve", "serve_batch", "make_reply"]


def _number(value):
    """Returns a float, or the protocol's string for a non-finite value."""
    value = float(value)
    if math.isnan(value):
        return "NaN"
    if math.isinf(value):
        return "Infinity" if value > 0 else "-Infinity"
    return value


def _split_result(result):
    """Splits what a fitness function returned into (fitness, measures)."""
    if isinstance(result, dict):
        if "fitness" not in result:
            raise ValueError("a result dict needs the key 'fitness'")
        return result["fitness"], result.get("measures") or {}
    if isinstance(result, (tuple, list)):
        if len(result) != 2:
            raise ValueError("a result tuple is (fitness, measures)")
        return result[0], result[1] or {}
    return result, {}


def make_reply(request_id, result):
    """Returns the reply line (without newline) for `request_id` and a fitness function's
    result: a number, (number, {name: number}) or {"fitness": number, "measures": {...}}.
    Raises ValueError/TypeError if the result has none of these forms."""
    fitness, measures = _split_result(result)
    if not isinstance(measures, dict):
        raise TypeError("measures must be a dict of name -> number")
    reply = {"id": request_id, "fitness": _number(fitness),
             "measures": {str(k): _number(v) for k, v in measures.items()}}
    return json.dumps(reply, allow_nan=False)


def _error_reply(request_id, error):
    text = "%s: %s" % (type(error).__name__, error)
    return json.dumps({"id": request_id, "error": text})


class _Reader:
    """Reads request lines from a file descriptor with a buffer of its own, so it can tell
    without blocking whether another line is already there (Python's buffered stdin cannot:
    its peek() may block). Falls back to readline() for streams without a descriptor."""

    def __init__(self, stream):
        self.stream = stream
        self.buffer = b""
        self.eof = False
        try:
            self.fd = stream.fileno()
        except (OSError, ValueError, AttributeError):
            self.fd = None

    def readline(self):
        """The next line (str, with its newline), or "" at the end of input."""
        if self.fd is None:
            return self.stream.readline()
        while b"\n" not in self.buffer and not self.eof:
            chunk = os.read(self.fd, 65536)
            if not chunk:
                self.eof = True
            self.buffer += chunk
        if b"\n" in self.buffer:
            line, self.buffer = self.buffer.split(b"\n", 1)
            return line.decode("utf-8", "replace") + "\n"
        line, self.buffer = self.buffer, b""
        return line.decode("utf-8", "replace")

    def more_waiting(self):
        """True if input is waiting (flush once per burst of requests)."""
        if self.fd is None:
            return False
        if self.buffer:
            return True
        try:
            ready, _, _ = select.select([self.fd], [], [], 0)
        except (OSError, ValueError):
            return False
        return bool(ready)


def _parse_request(line):
    """Returns (id, genome, seed) or raises ValueError."""
    request = json.loads(line)
    if not isinstance(request, dict) or "id" not in request:
        raise ValueError("a request is an object with an id")
    return request["id"], request.get("genome", []), request.get("seed", 0)


class _Protocol:
    """Holds the real stdin/stdout and sends user prints to stderr meanwhile."""

    def __init__(self, stdin=None, stdout=None):
        self.stdin = _Reader(stdin if stdin is not None else sys.stdin)
        self.out = stdout if stdout is not None else sys.stdout
        self.redirect = stdout is None

    def __enter__(self):
        if self.redirect:
            self.saved = sys.stdout
            sys.stdout = sys.stderr
        return self

    def __exit__(self, *exc):
        if self.redirect:
            sys.stdout = self.saved
        return False

    def lines(self):
        """Yields the non-empty request lines until end of input."""
        while True:
            line = self.stdin.readline()
            if not line:
                return
            line = line.strip()
            if line:
                yield line

    def send(self, replies):
        for reply in replies:
            self.out.write(reply + "\n")
        if not self.stdin.more_waiting():
            self.out.flush()

    def finish(self):
        try:
            self.out.flush()
        except (OSError, ValueError):
            pass


def serve(fitness, stdin=None, stdout=None):
    """Answers evo's requests with ``fitness(genome, seed)`` until stdin ends.

    `fitness` gets the genome as a list of floats (ints for INTEGER genomes) and the seed as
    an int, and returns a float, a tuple ``(float, {name: float})`` or a dict
    ``{"fitness": float, "measures": {...}}``. An exception it raises becomes the reply
    ``{"id": ..., "error": "<ExceptionType>: message"}`` and serving goes on. `stdin` and
    `stdout` default to the process's (tests pass their own streams; then stdout is not
    redirected).
    """
    with _Protocol(stdin, stdout) as protocol:
        for line in protocol.lines():
            try:
                request_id, genome, seed = _parse_request(line)
            except ValueError as error:
                print("evo_evaluator: unreadable request %r: %s" % (line[:80], error),
                      file=sys.stderr)
                continue
            try:
                reply = make_reply(request_id, fitness(genome, seed))
            except Exception as error:  # the user's code: report, keep serving
                traceback.print_exc(file=sys.stderr)
                reply = _error_reply(request_id, error)
            protocol.send([reply])
        protocol.finish()


def serve_batch(fitness_batch, stdin=None, stdout=None):
    """Like serve(), with ``fitness_batch([(genome, seed), ...])`` returning one result per
    pair (same forms as serve's), for the requests that are waiting at once (up to the job's
    max_in_flight; vectorise with numpy, say). An exception fails the whole burst; a result
    list of the wrong length fails it too.
    """
    with _Protocol(stdin, stdout) as protocol:
        lines = protocol.lines()
        for first in lines:
            burst = [first]
            while protocol.stdin.more_waiting():
                line = protocol.stdin.readline()
                if not line:
                    break
                if line.strip():
                    burst.append(line.strip())
            requests = []
            for line in burst:
                try:
                    requests.append(_parse_request(line))
                except ValueError as error:
                    print("evo_evaluator: unreadable request %r: %s" % (line[:80], error),
                          file=sys.stderr)
            if not requests:
                continue
            try:
                results = list(fitness_batch([(g, s) for _, g, s in requests]))
                if len(results) != len(requests):
                    raise ValueError("fitness_batch returned %d results for %d genomes"
                                     % (len(results), len(requests)))
            except Exception as error:
                traceback.print_exc(file=sys.stderr)
                protocol.send([_error_reply(i, error) for i, _, _ in requests])
                continue
            replies = []
            for (request_id, _, _), result in zip(requests, results):
                try:
                    replies.append(make_reply(request_id, result))
                except Exception as error:
                    replies.append(_error_reply(request_id, error))
            protocol.send(replies)
        protocol.finish()
