"""The six methods, each run on a Task until its step budget has no room for another generation.

Every method returns the same record: the best return of each generation (the method's own view of its
population), the steps used after each generation, and the genome it would deploy, from the last
generation it was told in full (the one the budget cut short is dropped). Settings are the
libraries' defaults unless a line below says otherwise and why; nothing was tuned on these tasks.

- anv1, anv1_adaptive: anv1.Anv1Strategy with the library's defaults (population 50, royal family 4,
  uniform mutation of magnitude 0.5, U(-1, 1) start); _adaptive adds magnitude_adaptation='one_fifth'
  with the library's default bounds. Deploys the Winner of the last generation.
- anv2: anv1.Anv2Strategy with the library's defaults (population 50 and ANv1's operators as above;
  ANv2's own: 3 re-evaluated elites judged by a lower confidence bound, change and stagnation detection
  with hypermutation, random and elite immigrants, behavioural diversity, memory of past Winners). Its
  probes are None: the strategy draws 32 probe inputs from U(-1, 1) from the run's seed. task.py does not
  keep the observation bounds, and they are no usable box here: Hopper-v5's are (-inf, inf), Acrobot-v1's
  are [-1, 1] for its cosines and sines and +-4 pi, +-9 pi for its angular velocities. Deploys the Winner
  of the last generation, as anv1 (the told generation's best, not the next ask()'s row 0).
- anv2_recurrent: anv2 as above on the Elman version of the policy (the hidden layer's last values fed
  back, 16 x 16 more weights, starting at 0 by the library's default: the initial nets act
  feedforward). Measured, not expected to win: Acrobot-v1 and Hopper-v5 observe their velocities, so a
  memory has little to add.
- batchu: anv1.BatchuStrategy with its defaults (population 50, layer-swap crossover of the
  input->hidden matrix, per-site mutation, Glorot start): the baseline's GA operators on the same policy.
  Deploys the Winner of the last generation.
- cma: pycma's CMAEvolutionStrategy from x0 = 0 with sigma0 = 0.5 (the scale of anv1's mutation),
  its default population 4 + 3 ln(P). It minimises, so it is told -return. Deploys the distribution mean
  (xfavorite, pycma's own recommendation for noisy objectives).
- pygad: pygad.GA with 50 solutions, 10 parents mating and PyGAD's default operators (steady-state
  selection, single-point crossover, random mutation of 10% of the genes in [-1, 1], one elite kept
  without re-evaluation); the initial range is set to [-1, 1] as anv1's (PyGAD's default is [-4, 4]).
  Deploys the best solution of the last generation by PyGAD's own fitness.
"""
from __future__ import annotations

import numpy as np

import anv1
from task import BudgetSpent, StepBudget, Task, generation_seed

POPULATION = 50  # ANv1's, the baseline's and PyGAD's; pycma keeps its own default
NAMES = ("anv1", "anv1_adaptive", "anv2", "anv2_recurrent", "batchu", "cma", "pygad")


def is_recurrent(name: str) -> bool:
    """Whether method `name` trains the Elman version of the policy (task.py)."""
    return name.endswith("_recurrent")


def _record(best: list[float], steps: list[int], genome, population: int) -> dict:
    if not best:
        raise ValueError(f"the step budget does not fit one generation of {population} episodes")
    return {"best_per_generation": best, "steps_per_generation": steps, "generations": len(best),
            "population": population, "final_genome": np.asarray(genome, dtype=np.float64).tolist()}


def _ask_tell(task: Task, budget: StepBudget, seed: int, ask, tell, population: int):
    """The loop shared by the ask/tell methods, until the budget runs out; `tell` takes (population,
    returns)."""
    best, steps = [], []
    g = 0
    while True:
        pop = ask()
        try:
            returns = task.evaluate(pop, [generation_seed(seed, g)] * len(pop), budget)
        except BudgetSpent:
            break
        tell(pop, returns)
        best.append(float(np.max(returns)))
        steps.append(budget.used)
        g += 1
    return best, steps


def run_anv1(task: Task, budget: StepBudget, seed: int, adaptive: bool) -> dict:
    kw = {"magnitude_adaptation": "one_fifth"} if adaptive else {}
    es = anv1.Anv1Strategy(task.shape, seed, population=POPULATION, **kw)
    best, steps = _ask_tell(task, budget, seed, es.ask, lambda pop, f: es.tell(f), POPULATION)
    rec = _record(best, steps, es.best.genome if es.best else None, POPULATION)
    rec["final_magnitude"] = float(es.magnitude)
    return rec


def run_anv2(task: Task, budget: StepBudget, seed: int) -> dict:
    es = anv1.Anv2Strategy(task.shape, seed, population=POPULATION, probes=None)
    best, steps = _ask_tell(task, budget, seed, es.ask, lambda pop, f: es.tell(f), POPULATION)
    rec = _record(best, steps, es.best.genome if es.best else None, POPULATION)
    # What ANv2 did, and the settings it ran with: the defaults are the built extension's, which the
    # version hash names; the probes are recorded by their shape only (drawn from the seed).
    config = {k: v for k, v in es.config.items() if k != "probes"}
    config["probes_shape"] = list(np.shape(es.config["probes"]))
    rec.update({"final_magnitude": float(es.magnitude), "changes": int(es.changes),
                "stagnations": int(es.stagnations), "noise": float(es.noise), "anv2_config": config})
    return rec


def run_batchu(task: Task, budget: StepBudget, seed: int) -> dict:
    es = anv1.BatchuStrategy(task.shape, seed, population=POPULATION)
    best, steps = _ask_tell(task, budget, seed, es.ask, lambda pop, f: es.tell(f), POPULATION)
    return _record(best, steps, es.best.genome if es.best else None, POPULATION)


def run_cma(task: Task, budget: StepBudget, seed: int) -> dict:
    import cma

    es = cma.CMAEvolutionStrategy(np.zeros(task.num_params), 0.5, {"seed": seed, "verbose": -9})
    lam = int(es.popsize)

    def ask():
        return np.asarray(es.ask())

    def tell(pop, returns):
        es.tell(list(pop), (-returns).tolist())

    best, steps = _ask_tell(task, budget, seed, ask, tell, lam)
    return _record(best, steps, es.result.xfavorite, lam)


def run_pygad(task: Task, budget: StepBudget, seed: int) -> dict:
    import logging

    import pygad

    best, steps = [], []
    deploy = []  # the best solution of the last fully evaluated generation

    def fitness(ga, solutions, indices):
        # PyGAD asks only for rows it has no fitness for (the kept elite is not re-evaluated); one call
        # per generation, since the batch is the whole population. BudgetSpent propagates out of
        # ga.run(): PyGAD has no other way to stop in the middle of an evaluation.
        g = len(best)
        return task.evaluate(np.asarray(solutions), [generation_seed(seed, g)] * len(solutions), budget).tolist()

    def on_fitness(ga, population_fitness):
        # Called once per generation with the population and the fitness that belong together.
        i = int(np.argmax(population_fitness))
        best.append(float(population_fitness[i]))
        steps.append(budget.used)
        deploy[:] = [np.array(ga.population[i], dtype=np.float64)]

    quiet = logging.getLogger("larger_tasks.pygad")  # PyGAD logs the exception that ends the run
    quiet.addHandler(logging.NullHandler())
    quiet.propagate = False
    ga = pygad.GA(num_generations=10**6, num_parents_mating=10, sol_per_pop=POPULATION,
                  num_genes=task.num_params, fitness_func=fitness, fitness_batch_size=POPULATION,
                  init_range_low=-1.0, init_range_high=1.0, on_fitness=on_fitness,
                  random_seed=seed, suppress_warnings=True, logger=quiet)
    try:
        ga.run()
    except BudgetSpent:
        pass
    return _record(best, steps, deploy[0] if deploy else None, POPULATION)


def run(name: str, task: Task, budget: StepBudget, seed: int) -> dict:
    if name == "anv1":
        return run_anv1(task, budget, seed, adaptive=False)
    if name == "anv1_adaptive":
        return run_anv1(task, budget, seed, adaptive=True)
    if name in ("anv2", "anv2_recurrent"):
        if task.recurrent != is_recurrent(name):
            raise ValueError(f"method {name!r} needs a Task with recurrent={is_recurrent(name)}")
        return run_anv2(task, budget, seed)
    if name == "batchu":
        return run_batchu(task, budget, seed)
    if name == "cma":
        return run_cma(task, budget, seed)
    if name == "pygad":
        return run_pygad(task, budget, seed)
    raise ValueError(f"unknown method {name!r}; one of {', '.join(NAMES)}")


def versions() -> dict:
    """Every peer library's version, recorded beside each result; anv1's built extension is named by its
    hash as well, since the version number does not change between builds."""
    import hashlib
    import platform
    from pathlib import Path

    import cma
    import gymnasium
    import mujoco
    import pygad

    evolve = Path(anv1._evolve.__file__).read_bytes()
    return {"anv1": anv1.__version__, "anv1_evolve_sha256": hashlib.sha256(evolve).hexdigest()[:16], "cma": cma.__version__, "pygad": pygad.__version__,
            "gymnasium": gymnasium.__version__, "mujoco": mujoco.__version__, "numpy": np.__version__,
            "python": platform.python_version()}
