# The sphere function, sum of x_i^2, minimised by evo (sphere.textproto: minimize: true).
# evo starts this program and sends it genomes on stdin; evo_evaluator answers on stdout.
from evo_evaluator import serve


def sphere(genome, seed):
    value = sum(x * x for x in genome)
    return value, {"distance_to_optimum": value ** 0.5}


if __name__ == "__main__":
    serve(sphere)
