# Cart-pole balancing (Barto, Sutton and Anderson 1983) by a linear controller
#   force = clip(w . [x, x_dot, theta, theta_dot] + b, -10, 10) N,
# genome = [w1, w2, w3, w4, b]. Euler steps of 0.02 s; the episode ends when the pole leans
# over 12 degrees or the cart leaves [-2.4, 2.4] m. Fitness = steps balanced (max 500), maximised.
# The seed draws the start state (each of the 4 variables uniform in [-0.05, 0.05]).
import numpy as np

from evo_evaluator import serve

GRAVITY, CART_MASS, POLE_MASS, HALF_LENGTH = 9.8, 1.0, 0.1, 0.5
TOTAL_MASS = CART_MASS + POLE_MASS
POLE_MOMENT = POLE_MASS * HALF_LENGTH
MAX_FORCE, TAU, MAX_STEPS = 10.0, 0.02, 500
THETA_LIMIT, X_LIMIT = 12 * 2 * np.pi / 360, 2.4


def balance(genome, seed):
    w = np.asarray(genome[:4], dtype=float)
    b = float(genome[4])
    state = np.random.default_rng(seed).uniform(-0.05, 0.05, size=4)
    steps = 0
    while steps < MAX_STEPS:
        x, x_dot, theta, theta_dot = state
        if abs(x) > X_LIMIT or abs(theta) > THETA_LIMIT:
            break
        force = float(np.clip(w @ state + b, -MAX_FORCE, MAX_FORCE))
        cos, sin = np.cos(theta), np.sin(theta)
        temp = (force + POLE_MOMENT * theta_dot ** 2 * sin) / TOTAL_MASS
        theta_acc = (GRAVITY * sin - cos * temp) / (
            HALF_LENGTH * (4.0 / 3.0 - POLE_MASS * cos ** 2 / TOTAL_MASS))
        x_acc = temp - POLE_MOMENT * theta_acc * cos / TOTAL_MASS
        state = state + TAU * np.array([x_dot, x_acc, theta_dot, theta_acc])
        steps += 1
    return float(steps), {"final_x": float(state[0]), "final_theta": float(state[2])}


if __name__ == "__main__":
    serve(balance)
