"""Unit tests of python/evo_evaluator.py: the reply forms, errors, non-finite values, the
batch API, and a real child process whose print() calls must not reach the protocol."""

import io
import json
import math
import os
import subprocess
import sys
import textwrap
import unittest

import evo_evaluator
from evo_evaluator import make_reply, serve, serve_batch

HERE = os.path.dirname(os.path.abspath(__file__))
MODULE_DIR = os.path.dirname(os.path.abspath(evo_evaluator.__file__))


def requests(*pairs):
    return io.StringIO("".join(
        json.dumps({"id": i + 1, "genome": g, "seed": s}) + "\n" for i, (g, s) in enumerate(pairs)))


def replies(out):
    return [json.loads(line) for line in out.getvalue().splitlines()]


class MakeReplyTest(unittest.TestCase):
    def test_forms_of_a_result(self):
        self.assertEqual(json.loads(make_reply(3, 1.5)), {"id": 3, "fitness": 1.5, "measures": {}})
        self.assertEqual(json.loads(make_reply(3, (2, {"d": 1}))),
                         {"id": 3, "fitness": 2.0, "measures": {"d": 1.0}})
        self.assertEqual(json.loads(make_reply(4, {"fitness": -1, "measures": {"e": 0.5}})),
                         {"id": 4, "fitness": -1.0, "measures": {"e": 0.5}})

    def test_non_finite_values_are_strings(self):
        reply = json.loads(make_reply(1, (math.nan, {"a": math.inf, "b": -math.inf})))
        self.assertEqual(reply["fitness"], "NaN")
        self.assertEqual(reply["measures"], {"a": "Infinity", "b": "-Infinity"})
        self.assertEqual(json.loads(make_reply(1, -math.inf))["fitness"], "-Infinity")

    def test_bad_results_raise(self):
        with self.assertRaises(ValueError):
            make_reply(1, {"measures": {}})
        with self.assertRaises(ValueError):
            make_reply(1, (1, 2, 3))
        with self.assertRaises((TypeError, ValueError)):
            make_reply(1, "high")


class ServeTest(unittest.TestCase):
    def test_answers_in_order_with_the_genome_and_seed(self):
        out = io.StringIO()
        serve(lambda g, s: (sum(g), {"seed": s}), requests(([1.0, 2.0], 7), ([0.5], 8)), out)
        self.assertEqual(replies(out), [
            {"id": 1, "fitness": 3.0, "measures": {"seed": 7.0}},
            {"id": 2, "fitness": 0.5, "measures": {"seed": 8.0}},
        ])

    def test_an_exception_becomes_an_error_reply_and_serving_goes_on(self):
        def fitness(genome, seed):
            if genome[0] < 0:
                raise ValueError("negative gene")
            return genome[0]

        out = io.StringIO()
        saved, sys.stderr = sys.stderr, io.StringIO()  # the traceback goes to stderr
        try:
            serve(fitness, requests(([-1.0], 0), ([2.0], 0)), out)
        finally:
            sys.stderr = saved
        self.assertEqual(replies(out), [
            {"id": 1, "error": "ValueError: negative gene"},
            {"id": 2, "fitness": 2.0, "measures": {}},
        ])

    def test_a_bad_result_becomes_an_error_reply(self):
        out = io.StringIO()
        saved, sys.stderr = sys.stderr, io.StringIO()
        try:
            serve(lambda g, s: "high", requests(([1.0], 0)), out)
        finally:
            sys.stderr = saved
        self.assertEqual(replies(out)[0]["id"], 1)
        self.assertIn("ValueError", replies(out)[0]["error"])


class ServeBatchTest(unittest.TestCase):
    def test_one_result_per_genome(self):
        out = io.StringIO()
        serve_batch(lambda pairs: [(g[0] * 2, {"s": s}) for g, s in pairs],
                    requests(([1.0], 5), ([2.0], 6), ([3.0], 7)), out)
        self.assertEqual([r["fitness"] for r in replies(out)], [2.0, 4.0, 6.0])
        self.assertEqual([r["id"] for r in replies(out)], [1, 2, 3])

    def test_an_exception_fails_the_burst_with_errors(self):
        out = io.StringIO()
        saved, sys.stderr = sys.stderr, io.StringIO()
        try:
            serve_batch(lambda pairs: 1 / 0, requests(([1.0], 5)), out)
        finally:
            sys.stderr = saved
        self.assertEqual(replies(out), [{"id": 1, "error": "ZeroDivisionError: division by zero"}])


class ChildProcessTest(unittest.TestCase):
    def run_child(self, body, lines):
        program = textwrap.dedent(body)
        env = dict(os.environ, PYTHONPATH=MODULE_DIR)
        child = subprocess.run([sys.executable, "-c", program], input="".join(lines), text=True,
                               capture_output=True, env=env, timeout=30)
        self.assertEqual(child.returncode, 0, child.stderr)
        return child

    def test_print_goes_to_stderr_and_replies_to_stdout(self):
        child = self.run_child("""
            from evo_evaluator import serve
            def f(genome, seed):
                print("debugging output", genome)
                return -sum(x * x for x in genome)
            serve(f)
        """, [json.dumps({"id": i, "genome": [float(i), 1.0], "seed": i}) + "\n"
              for i in range(1, 51)])
        got = [json.loads(line) for line in child.stdout.splitlines()]
        self.assertEqual([r["id"] for r in got], list(range(1, 51)))
        self.assertEqual(got[2]["fitness"], -(9.0 + 1.0))
        self.assertIn("debugging output", child.stderr)

    def test_serve_batch_in_a_child_gets_bursts(self):
        child = self.run_child("""
            import sys
            from evo_evaluator import serve_batch
            def f(pairs):
                sys.stderr.write("burst %d\\n" % len(pairs))
                return [g[0] for g, s in pairs]
            serve_batch(f)
        """, [json.dumps({"id": i, "genome": [float(i)], "seed": 0}) + "\n" for i in range(1, 21)])
        got = [json.loads(line) for line in child.stdout.splitlines()]
        self.assertEqual([r["fitness"] for r in got], [float(i) for i in range(1, 21)])


if __name__ == "__main__":
    unittest.main()
