"""The catalogue of typical wrong answers, each with what to change.

Each entry is a wrong version of the package's function, written as a learner might write it.
A checker runs these on the same inputs as the learner's code; the one that reproduces the
learner's results names the mistake (see `checking.name_mistake`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Collection, Iterable, Mapping
from functools import partial
from typing import Any, Literal

import numpy as np

# --- choosing the greedy action: (Qtable, state) -> action --------------------------------------

def _column_argmax(q, s):
    return int(np.argmax(q, axis=0)[s]) if s < q.shape[1] else "IndexError"


GREEDY = [
    ("you picked the worst action: the greedy action is np.argmax(Qtable[state]), not argmin",
     lambda q, s: int(np.argmin(q[s]))),
    ("np.argmax(Qtable) searches the whole table and gives a flat index: take the best action of "
     "this state's row, np.argmax(Qtable[state])", lambda q, s: int(np.argmax(q))),
    ("argmax over the wrong axis: np.argmax(Qtable, axis=0) compares states; the greedy action is "
     "np.argmax(Qtable[state]), the best column of this state's row", _column_argmax),
    ("you returned the best value, not the best action: np.argmax(Qtable[state]) (not np.max)",
     lambda q, s: float(np.max(q[s]))),
    ("your code gives action 0 whatever the table says: the greedy action is "
     "np.argmax(Qtable[state])", lambda q, s: 0),
]

STALE_STATE = ("your loop never moves on: after each step set state = new_state, so the next "
               "action is chosen where the agent now is")

# --- exploring --------------------------------------------------------------------------------

INVERTED = ("you explore with probability 1 - epsilon: the comparison is the wrong way round; "
            "explore when rng.random() < epsilon")
NEVER_EXPLORES = ("your code never explores: with probability epsilon it must take a random "
                  "action, rng.integers(n_actions)")
ALWAYS_EXPLORES = ("your code always takes a random action: only with probability epsilon "
                   "(rng.random() < epsilon); otherwise the greedy one")
GLOBAL_RANDOM = ("you drew from np.random (or Python's random), not from the rng argument: use "
                 "rng.random() and rng.integers(n_actions), so a seed reproduces the run")
OTHER_GENERATOR = ("a random action came from somewhere other than the rng argument (a "
                   "np.random.default_rng() of your own, inside or outside the function?): draw "
                   "with rng.random() and rng.integers(n_actions)")
IGNORED_ACTION = ("your loop drew a random action but stepped with another one: pass env.step the "
                  "action epsilon_greedy chose")
ACTION_SPACE_SAMPLE = ("env.action_space.sample() draws from the env's own generator, which the "
                       "seed does not control: draw the random action with rng.integers(n_actions)")


def exploring_draw(options: Iterable[object], n_actions: int, n_states: int, greedy: Collection[int],
                   action: object = None) -> str | None:
    """What is wrong with drawing the random action from `options` (None if it is all actions)."""
    options = tuple(options)
    if options == tuple(range(n_actions)):
        return None
    if options == tuple(range(n_states)):
        return ("len(Qtable) is the number of states: draw the random action from "
                f"Qtable.shape[1] = {n_actions} actions, rng.integers(Qtable.shape[1])")
    if len(options) == n_actions - 1 and set(options) == set(range(n_actions)) - set(greedy):
        return ("when exploring, every action can come up, the greedy one too: "
                "rng.integers(n_actions)")
    if options == tuple(range(n_actions - 1)):
        return ("rng.integers(n) already stops at n - 1: rng.integers(n_actions - 1) never picks "
                "the last action; use rng.integers(n_actions)")
    if options == tuple(range(1, n_actions)):
        return "rng.integers(1, n_actions) never picks action 0: use rng.integers(n_actions)"
    if action in greedy:
        return ("a draw from rng picked a best action: if it breaks a tie between equally good "
                "actions, break ties with np.argmax (the lowest action), as the course does, or "
                "draw among those actions, rng.choice(best): the checker follows every draw")
    return (f"the random action was drawn from {len(options)} choices, but this table has "
            f"{n_actions} actions: rng.integers(Qtable.shape[1])")


def exploring_rate(epsilons: Iterable[float], probabilities: Iterable[float | None]) -> str | None:
    """What is wrong when code explores with these probabilities at these epsilons (None: nothing)."""
    pairs = [(e, p) for e, p in zip(epsilons, probabilities) if p is not None]
    if all(math.isclose(p, e, abs_tol=1e-9) for e, p in pairs):
        return None
    if all(math.isclose(p, 1 - e, abs_tol=1e-9) for e, p in pairs):
        return INVERTED
    if all(p == 0 for e, p in pairs):
        return NEVER_EXPLORES
    if all(p == 1 for e, p in pairs):
        return ALWAYS_EXPLORES
    ratios = {round(p / e, 9) for e, p in pairs if e > 0}
    if len(ratios) == 1 and all(p == 0 for e, p in pairs if e == 0):
        ratio = ratios.pop()
        return (f"your code explores with probability {ratio:.4g} x epsilon: epsilon is already "
                "the probability, from 0 to 1, so compare it with the draw itself, rng.random() "
                "< epsilon (not rng.random() * 100, or epsilon scaled)")
    if all(abs(p - e) <= 0.01 + 1e-9 for e, p in pairs):
        e, p = next((e, p) for e, p in pairs if not math.isclose(p, e, abs_tol=1e-9))
        return (f"with epsilon={e:.4g} your code explores with probability {p:.4g}: it rounds "
                "epsilon (a whole-number draw such as rng.integers(100) < int(epsilon * 100) "
                "explores in whole percents); compare a float draw, rng.random() < epsilon")
    e, p = next((e, p) for e, p in pairs if not math.isclose(p, e, abs_tol=1e-9))
    return (f"with epsilon={e:.4g} your code explores with probability {p:.4g}: explore when "
            "rng.random() < epsilon")

# --- the epsilon schedule: (episode, min_epsilon, max_epsilon, decay_rate) -> epsilon ----------


DECAY = [
    ("epsilon grows with the episodes: the exponent must be negative, exp(-decay_rate * episode)",
     lambda e, lo, hi, r: lo + (hi - lo) * math.exp(r * e)),
    ("min_epsilon and max_epsilon are swapped: epsilon starts at max_epsilon and falls towards "
     "min_epsilon", lambda e, lo, hi, r: hi + (lo - hi) * math.exp(-r * e)),
    ("forgot the floor: epsilon must approach min_epsilon, not 0: min_epsilon + (max_epsilon - "
     "min_epsilon) * exp(-decay_rate * episode)", lambda e, lo, hi, r: hi * math.exp(-r * e)),
    ("forgot to add min_epsilon: min_epsilon + (max_epsilon - min_epsilon) * exp(-decay_rate * "
     "episode)", lambda e, lo, hi, r: (hi - lo) * math.exp(-r * e)),
    ("multiply the exponential by (max_epsilon - min_epsilon), not by max_epsilon",
     lambda e, lo, hi, r: lo + hi * math.exp(-r * e)),
    ("that floors epsilon by clipping, max(min_epsilon, max_epsilon * exp(...)); the course's "
     "schedule adds the floor: min_epsilon + (max_epsilon - min_epsilon) * exp(-decay_rate * episode)",
     lambda e, lo, hi, r: max(lo, hi * math.exp(-r * e))),
    ("that is a linear decay; the course's is exponential: min_epsilon + (max_epsilon - "
     "min_epsilon) * exp(-decay_rate * episode)",
     lambda e, lo, hi, r: lo + (hi - lo) * max(0.0, 1 - r * e)),
    ("that is a linear decay; the course's is exponential: min_epsilon + (max_epsilon - "
     "min_epsilon) * exp(-decay_rate * episode)", lambda e, lo, hi, r: max(lo, hi - r * e)),
    ("that is a geometric decay, (1 - decay_rate) ** episode; use exp(-decay_rate * episode)",
     lambda e, lo, hi, r: lo + (hi - lo) * (1 - r) ** e),
    ("off by one episode: the first episode (episode 0) must use max_epsilon, "
     "exp(-decay_rate * episode)", lambda e, lo, hi, r: lo + (hi - lo) * math.exp(-r * (e + 1))),
    ("off by one episode: use exp(-decay_rate * episode) with the episode's own number",
     lambda e, lo, hi, r: lo + (hi - lo) * math.exp(-r * (e - 1))),
]

CONSTANT_EPSILON = ("epsilon never changes from one episode to the next: compute it at the start "
                    "of every episode with decay_epsilon(episode, ...)")
EPSILON_PER_STEP = ("epsilon changes within an episode: compute it once per episode, from the "
                    "episode number (not the step or a running count)")
HARD_CODED_SCHEDULE = ("your schedule does not use the config's values: decay_epsilon(episode, "
                       "config.min_epsilon, config.max_epsilon, config.decay_rate)")

# --- the update rules: variants of one TD update ------------------------------------------------


def td_update(q: np.ndarray, c: Mapping[str, Any], *,
              future: Callable[[np.ndarray, Mapping[str, Any]], float],
              terminal: Literal["drop", "inverted", "self_loop", "only_self_loop", "zero",
                                "keep"] = "drop",
              sign: int = 1,
              rate: Literal["alpha", "none", "target_only", "td", "no_minus"] = "alpha",
              discount: bool | Literal["all", "lr"] = True, reward: bool = True,
              write: Literal["cell", "row", "new_state"] | None = "cell",
              returns: Literal["td", "new", "target", "lr_td", "none", "td_after"] = "td",
              ) -> float | None:
    """One TD update of q at case c with the given parts (the defaults are the right ones)."""
    s, a = c["state"], c["action"]
    old = q[s, a]
    if terminal == "drop":
        ahead = 0.0 if c["terminated"] else future(q, c)
    elif terminal == "inverted":
        ahead = future(q, c) if c["terminated"] else 0.0
    elif terminal == "self_loop":
        ahead = 0.0 if c["terminated"] or c["new_state"] == s else future(q, c)
    elif terminal == "only_self_loop":
        ahead = 0.0 if c["new_state"] == s else future(q, c)
    else:
        ahead = future(q, c)
    gamma = {True: c["discount_factor"], False: 1.0, "all": c["discount_factor"],
             "lr": c["learning_rate"]}[discount]
    target = (c["reward"] if reward else 0.0) + gamma * ahead
    if terminal == "zero" and c["terminated"]:
        target = 0.0
    if discount == "all":
        target = c["discount_factor"] * (c["reward"] + ahead)
    td = target - old
    new = {"alpha": old + sign * c["learning_rate"] * td, "none": target,
           "target_only": c["learning_rate"] * target, "td": td,
           "no_minus": old + c["learning_rate"] * target}[rate]
    if write == "cell":
        q[s, a] = new
    elif write == "row":
        q[s] = new
    elif write == "new_state":
        q[c["new_state"], a] = new
    return {"td": td, "new": new, "target": target, "lr_td": c["learning_rate"] * td,
            "none": None, "td_after": target - new}[returns]


def _max_next(q, c):
    return q[c["new_state"]].max()


def _general(future, what_future):
    """Mistakes any of the three rules can have; what_future names the rule's future value."""
    u = partial(td_update, future=future)
    return [
        ("when terminated is True there is no next state: the target is the reward alone (drop "
         f"discount_factor * {what_future})", partial(u, terminal="keep")),
        ("the terminal test is the wrong way round: drop the future when terminated is True, keep "
         "it otherwise", partial(u, terminal="inverted")),
        ("new_state == state does not end the episode: an agent that stays where it is (against a "
         "wall) still has a future; drop it only when terminated is True",
         partial(u, terminal="self_loop")),
        ("you tested new_state == state instead of terminated: the future is dropped when the "
         "episode ends (terminated is True), and an agent that stays where it is still has one: "
         f"0.0 if terminated else {what_future}", partial(u, terminal="only_self_loop")),
        ("when terminated is True the target is the reward alone, not 0: keep the reward, drop "
         f"only discount_factor * {what_future}", partial(u, terminal="zero")),
        ("the TD error has the wrong sign: it is target - Qtable[state, action], and Q moves by "
         "+ learning_rate * TD error", partial(u, sign=-1)),
        ("forgot the learning rate: move Qtable[state, action] only learning_rate of the way, "
         "Q + learning_rate * (target - Q)", partial(u, rate="none")),
        ("you dropped the old value: the new value is Q + learning_rate * (target - Q), that is "
         "(1 - learning_rate) * Q + learning_rate * target", partial(u, rate="target_only")),
        ("you wrote the TD error into the table: write the new value, Q + learning_rate * TD error",
         partial(u, rate="td")),
        ("the TD error subtracts the old value: Q + learning_rate * (target - Q), not "
         "Q + learning_rate * target", partial(u, rate="no_minus", returns="target")),
        ("forgot the discount: multiply the next state's value by discount_factor",
         partial(u, discount=False)),
        ("the next state's value is multiplied by learning_rate: the discount is discount_factor, "
         f"reward + discount_factor * {what_future}", partial(u, discount="lr")),
        ("discount only the future: reward + discount_factor * future, not discount_factor * "
         "(reward + future)", partial(u, discount="all")),
        ("forgot the reward: the target is reward + discount_factor * future",
         partial(u, reward=False)),
        ("you returned the new value: write it into Qtable[state, action] (the table changes in "
         "place) and return the TD error", partial(u, write=None, returns="new")),
        ("Qtable did not change: write the new value into Qtable[state, action], in place",
         partial(u, write=None)),
        ("you wrote into the whole row Qtable[state]: write only Qtable[state, action]",
         partial(u, write="row")),
        ("you changed Qtable[new_state, action]: the update writes Qtable[state, action]",
         partial(u, write="new_state")),
        ("return the TD error (target - old Qtable[state, action]), not the new value",
         partial(u, returns="new")),
        ("return the TD error, not the target: subtract the old Qtable[state, action]",
         partial(u, returns="target")),
        ("return the TD error itself, not learning_rate * TD error", partial(u, returns="lr_td")),
        ("return the TD error: your function returns nothing (add `return td_error`)",
         partial(u, returns="none")),
        ("compute the TD error before you change Qtable[state, action]: from the new value it comes "
         "out (1 - learning_rate) times too small", partial(u, returns="td_after")),
    ]


def _future_after_writing(q, c):
    """Q-learning that moves the cell by the reward first and reads the future after that."""
    s, a, lr, gamma = c["state"], c["action"], c["learning_rate"], c["discount_factor"]
    old = q[s, a]
    q[s, a] = old + lr * (c["reward"] - old)
    future = 0.0 if c["terminated"] else q[c["new_state"]].max()
    q[s, a] += lr * gamma * future
    return c["reward"] + gamma * (0.0 if c["terminated"] else q[c["new_state"]].max()) - old


Q_LEARNING = _general(_max_next, "max(Qtable[new_state])") + [
    ("read the next state's value before you change Qtable[state, action]: when new_state == "
     "state (the agent stays put) your code reads the value it has just changed",
     _future_after_writing),
    ("the best next action may be the one just taken: the future is the max over all of "
     "Qtable[new_state], np.max(Qtable[new_state])",
     partial(td_update, future=lambda q, c: np.delete(q[c["new_state"]], c["action"]).max())),
    ("Q(s', a) values the next state by the action just taken: Q-learning's target takes the best "
     "next action, max(Qtable[new_state])",
     partial(td_update, future=lambda q, c: q[c["new_state"], c["action"]])),
    ("that is the mean of the next state's values: Q-learning's target takes their max, "
     "np.max(Qtable[new_state])", partial(td_update, future=lambda q, c: q[c["new_state"]].mean())),
    ("used min instead of max of the next state's values",
     partial(td_update, future=lambda q, c: q[c["new_state"]].min())),
    ("you valued the current state: the future is the next state's best value, "
     "np.max(Qtable[new_state])", partial(td_update, future=lambda q, c: q[c["state"]].max())),
    ("np.max(Qtable) is the largest value of the whole table: take the max of the next state's "
     "row, np.max(Qtable[new_state])", partial(td_update, future=lambda q, c: q.max())),
    ("np.argmax gives the best action's number, not its value: use np.max(Qtable[new_state])",
     partial(td_update, future=lambda q, c: float(q[c["new_state"]].argmax()))),
]

SARSA = _general(lambda q, c: q[c["new_state"], c["new_action"]],
                 "Qtable[new_state, new_action]") + [
    ("that is Q-learning's target (the best next action); SARSA uses the action it will really "
     "take, Qtable[new_state, new_action]", partial(td_update, future=_max_next)),
    ("Qtable[new_state, action] uses the old action: SARSA values the next state by the action it "
     "will take there, Qtable[new_state, new_action]",
     partial(td_update, future=lambda q, c: q[c["new_state"], c["action"]])),
    ("Qtable[state, new_action] is the current state's row: SARSA's future is "
     "Qtable[new_state, new_action]",
     partial(td_update, future=lambda q, c: q[c["state"], c["new_action"]])),
    ("that is the mean of the next state's values (Expected SARSA with epsilon 1): SARSA uses "
     "Qtable[new_state, new_action]", partial(td_update, future=lambda q, c: q[c["new_state"]].mean())),
]


def double_update(qa: np.ndarray, qb: np.ndarray, c: Mapping[str, Any], *,
                  choose: Literal["a", "b", "sum", "mean"] = "a", at: Literal["new", "now"] = "new",
                  value: Literal["a", "b", "mean", "min"] = "b",
                  terminal: Literal["drop", "keep"] = "drop", sign: int = 1,
                  rate: Literal["alpha", "none"] = "alpha", write: Literal["a", "b"] | None = "a",
                  old_from: Literal["a", "b"] = "a", returns: Literal["td", "new"] = "td") -> float:
    """One Double Q-learning update with the given parts (the defaults are the right ones)."""
    tables = {"a": qa, "b": qb, "sum": qa + qb, "mean": (qa + qb) / 2}
    s, a, s2 = c["state"], c["action"], c["new_state"]
    best = int(np.argmax(tables[choose][s2 if at == "new" else s]))
    ahead = min(qa[s2, best], qb[s2, best]) if value == "min" else tables[value][s2, best]
    if terminal == "drop" and c["terminated"]:
        ahead = 0.0
    target = c["reward"] + c["discount_factor"] * ahead
    td = target - tables[old_from][s, a]
    new = {"alpha": qa[s, a] + sign * c["learning_rate"] * td, "none": target}[rate]
    if write == "a":
        qa[s, a] = new
    elif write == "b":
        qb[s, a] = qb[s, a] + c["learning_rate"] * (target - qb[s, a])
    return {"td": td, "new": new}[returns]


DOUBLE_Q_LEARNING = [
    ("you valued the action with the table that chose it (that is plain Q-learning on Qtable_a): "
     "choose with np.argmax(Qtable_a[new_state]) and read its value from Qtable_b",
     partial(double_update, value="a")),
    ("the action came from Qtable_b's argmax: choose with np.argmax(Qtable_a[new_state]), and "
     "value it with Qtable_b", partial(double_update, choose="b")),
    ("the roles are swapped: Qtable_a chooses the next action (argmax) and Qtable_b values it",
     partial(double_update, choose="b", value="a")),
    ("you took the smaller of Qtable_a's and Qtable_b's values of the best next action: the value "
     "comes from Qtable_b alone, Qtable_b[new_state, np.argmax(Qtable_a[new_state])]",
     partial(double_update, value="min")),
    ("the best next action is chosen in new_state: np.argmax(Qtable_a[new_state]), not in state",
     partial(double_update, at="now")),
    ("the next action comes from Qtable_a alone, not from the sum of the tables (the sum is for "
     "choosing the actions the agent takes)", partial(double_update, choose="sum")),
    ("that values the next state with the mean of the two tables: the value comes from Qtable_b "
     "alone, at Qtable_a's best action", partial(double_update, choose="mean", value="mean")),
    ("when terminated is True there is no next state: the target is the reward alone",
     partial(double_update, terminal="keep")),
    ("the TD error has the wrong sign: it is target - Qtable_a[state, action]",
     partial(double_update, sign=-1)),
    ("forgot the learning rate: move Qtable_a[state, action] only learning_rate of the way",
     partial(double_update, rate="none")),
    ("the TD error subtracts Qtable_a[state, action], the value being updated, not Qtable_b's",
     partial(double_update, old_from="b")),
    ("you updated Qtable_b: update Qtable_a[state, action]; Qtable_b only values the next action "
     "(the caller swaps the tables on half of the steps)", partial(double_update, write="b")),
    ("you returned the new value: write it into Qtable_a[state, action] and return the TD error",
     partial(double_update, write=None, returns="new")),
    ("Qtable_a did not change: write the new value into Qtable_a[state, action], in place",
     partial(double_update, write=None)),
    ("return the TD error (target - old Qtable_a[state, action]), not the new value",
     partial(double_update, returns="new")),
]

# --- evaluation: (episode totals, step rewards, each episode's rewards) -> (mean, std) ------------

EVALUATION = [
    ("the episode's total is not reset: set it to 0 at the start of every episode",
     lambda totals, steps, episodes: (np.mean(np.cumsum(totals)), np.std(np.cumsum(totals)))),
    ("each episode's total keeps only its last reward: add every reward to it, total += reward "
     "(not total = reward)", lambda totals, steps, episodes: (np.mean([e[-1] for e in episodes]),
                                                               np.std([e[-1] for e in episodes]))),
    ("that is the variance: the spread is the standard deviation, np.std(rewards)",
     lambda totals, steps, episodes: (np.mean(totals), np.var(totals))),
    ("np.std(rewards) (ddof=0, as the article) is the spread asked for; you used ddof=1",
     lambda totals, steps, episodes: (np.mean(totals),
                                      np.std(totals, ddof=1) if len(totals) > 1 else np.nan)),
    ("return (mean_reward, std_reward), in this order",
     lambda totals, steps, episodes: (np.std(totals), np.mean(totals))),
    ("return the mean of the episode totals, not their sum",
     lambda totals, steps, episodes: (np.sum(totals), np.std(totals))),
    ("only the last episode was counted: append each episode's total to the list inside the "
     "episode loop", lambda totals, steps, episodes: (totals[-1], 0.0)),
    ("you averaged the rewards of single steps: add up each episode's rewards, then average the "
     "episode totals", lambda totals, steps, episodes: (np.mean(steps), np.std(steps))),
]

# --- the training loop: ways to replay its steps wrongly ----------------------------------------
# Each replays the steps a loop took, as (state, action, reward, new_state, terminated, truncated,
# episode start state) with the flag, states and settings a mistaken loop would give the update.

LOOP = {
    "terminated or truncated": (
        "the update got terminated=True on a step that was only truncated (the time limit): the "
        "next state still has a future, so pass terminated alone, not terminated or truncated"),
    "truncated": "you passed truncated where the update needs terminated",
    "terminated and not truncated": (
        "a step can be terminated and truncated at once, and then the episode did end: pass "
        "terminated as env.step returned it, not terminated and not truncated"),
    "never terminated": ("the update never got terminated=True: pass the terminated that env.step "
                         "returned, so the goal's value is the reward alone"),
    "stale state": ("your loop never moves to new_state: after each step set state = new_state, "
                    "so the next update starts from where the agent is"),
    "no last update": ("your loop breaks before it learns from the last step of an episode: "
                       "update first, then break"),
    "table per episode": ("you started from a new Q-table in every episode: create it once, "
                          "before the episode loop"),
    "fixed settings": ("use config.learning_rate and config.discount_factor in the update, not "
                       "fixed numbers"),
    "swapped settings": "learning_rate and discount_factor are swapped in your update call",
    "swapped states": "state and new_state are swapped in your update call",
    "moved first": ("your loop set state = new_state before the update, so it updated the new "
                    "state: update Qtable[state, action] for the state the action was taken in, "
                    "then move on"),
    "all zeros": ("the Q-table is still all zeros: call q_learning_update at every step, on the "
                  "table you return itself (a copy, Qtable.copy() or np.array(Qtable), takes the "
                  "update and is thrown away)"),
}

OWN_UPDATE = ("your q_learning_update is not right yet: run check_q_learning_update above and fix "
              "what it says")
"""Added to check_train's verdict when the loop is right but calls the learner's wrong update."""

# --- crashes: what a learner's exception usually means -------------------------------------------

CRASHES = [
    ("too many values to unpack (expected 4)", "env.step returns five values in Gymnasium: "
     "new_state, reward, terminated, truncated, info = env.step(action)"),
    ("only integers, slices", "is `state` a number? env.reset() returns a pair: state, info = "
     "env.reset()"),
    ("Cannot interpret", "np.zeros takes the shape as one tuple: np.zeros((state_space, action_space))"),
    ("is not defined", "run the cells above this one first, and check the spelling"),
    ("index out of range", "if it is seed[episode]: with an empty seed list, reset without a seed"),
    ("Seed must be", "reset with one seed per episode, env.reset(seed=seed[episode]), not the list"),
]
