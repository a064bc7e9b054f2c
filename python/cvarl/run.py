"""A run directory of ``cvarl run`` (docs/formats.md): its results, models and
learned agents, and its evaluations played again in SoccerEnv.

    run = cvarl.load_run("runs/paper")
    team = run.team("cva")                 # the learned robots
    print(run.evaluate("cva"), run.results["evaluation"]["sim"])
    print(run.evaluate("real"), run.results["table2"]["after"])   # --world both
"""
import glob
import json
import os

import numpy as np

from . import _cvarl
from .env import SoccerEnv
from .sysid import load_model

__all__ = ["load_run", "Run", "Team", "Agent", "StateObservationEnv", "EVALUATION_PHASE",
           "REAL_METHODS"]

# The phase number of the simulation's evaluation trials (their seeds,
# experiment/simulation.h).
EVALUATION_PHASE = _cvarl.EVALUATION_PHASE
# The methods of the real world (a run with --world both): Table 2's "after"
# (agents/real_*.json) and "before" (the simulation's CVA agents exploring).
REAL_METHODS = ("real_before", "real")


def load_run(path):
    """The run in directory `path` (a finished ``cvarl run --out path``)."""
    return Run(path)


class Run:
    """results (results.json as a dict), seed, config (the run's config.toml),
    models (dict "<observer>_<target>_<phase>" -> Model), methods (those with
    agents; "real_before" and "real" for a run with the real world),
    team(method), env(world), evaluate(method)."""

    def __init__(self, path):
        self.path = os.path.abspath(str(path))
        results = os.path.join(self.path, "results.json")
        try:
            with open(results) as f:
                self.results = json.load(f)
        except OSError as exc:
            raise ValueError(f"{results}: cannot read ({exc.strerror}): not a run directory") \
                from None
        except json.JSONDecodeError as exc:
            raise ValueError(f"{results}: not JSON ({exc})") from None
        if self.results.get("format") != "cvarl.results":
            raise ValueError(f"{results}: format is not \"cvarl.results\"")
        self.seed = int(self.results["seed"])
        self.config = os.path.join(self.path, "config.toml")
        self.models = {os.path.basename(p)[:-5]: load_model(p)
                       for p in sorted(glob.glob(os.path.join(self.path, "models", "*.json")))}
        names = [os.path.basename(p)[:-5]
                 for p in glob.glob(os.path.join(self.path, "agents", "*.json"))]
        self.methods = sorted({n.rsplit("_", 1)[0] for n in names if not n.startswith("real_")})
        if "random" in self.results.get("comparison", {}):
            self.methods.append("random")
        if any(n.startswith("real_") for n in names):
            self.methods.extend(REAL_METHODS)

    def __repr__(self):
        return f"Run({self.path!r}, seed={self.seed}, methods={self.methods})"

    def team(self, method="cva"):
        """The run's robots of `method` (agents over their state sources)."""
        return Team(self, method)

    def env(self, world="sim", **kwargs):
        """The run's world with its config: "sim", the simulation it learned in
        (the protocol's camera), or "real", the MuJoCo world of its real phase."""
        if world == "real":
            return SoccerEnv(config=self.config, world="real", seed=self.seed, **kwargs)
        if world != "sim":
            raise ValueError(f"world: {world!r} is not 'sim' or 'real'")
        return SoccerEnv(config=self.config, world="sim", camera="experiment", **kwargs)

    def state_env(self, method="cva", **kwargs):
        """run.env() of the method's world with the robots' states of `method`
        as observations (StateObservationEnv)."""
        world = "real" if method in REAL_METHODS else "sim"
        return StateObservationEnv(self, method, self.env(world, **kwargs))

    def trial_seed(self, index, phase=EVALUATION_PHASE):
        """The world seed of trial `index` of `phase` (experiment/trials.h)."""
        return _cvarl.trial_seed(self.seed, int(phase), int(index))

    def evaluate(self, method="cva", trials=None):
        """Plays the trials of the method's evaluation (their seeds, the robots as
        they acted there) in SoccerEnv: a simulation method's evaluation, or
        the real world's after ("real") or before ("real_before") trials.
        Returns trials, shoot_success, pass_success, clean_pass, collisions and
        avg_steps, the keys of results.json's batches."""
        team = self.team(method)
        env = self.env(team.world)
        trials = team.trials if trials is None else int(trials)
        if trials < 0:
            raise ValueError(f"trials: {trials} is negative")
        out = {"trials": trials, "shoot_success": 0, "pass_success": 0, "clean_pass": 0,
               "collisions": 0}
        steps = 0
        for k in range(trials):
            seed = self.trial_seed(k, team.phase)
            obs, infos = env.reset(options={"episode_seed": seed})
            team.reset(seed)
            seen = dict.fromkeys(("goal", "pass", "clean_pass", "collision"), False)
            while env.agents:
                obs, _, _, _, infos = env.step(team.act(obs, env.world_state(), infos))
                steps += 1
                for key, value in infos[env.possible_agents[0]]["events"].items():
                    if key in seen:
                        seen[key] = seen[key] or value
            out["shoot_success"] += seen["goal"]
            out["pass_success"] += seen["pass"]
            out["clean_pass"] += seen["clean_pass"]
            out["collisions"] += seen["collision"]
        out["avg_steps"] = steps / trials if trials else 0.0
        return out


class Team:
    """The robots of one method: agents (dict robot -> Agent); reset(seed) at a
    trial's start, then act(observations, state, infos) each step returns every
    robot's action as run_trials decides it (one engine per trial seeded with
    `seed`). world ("sim" or "real"), phase and trials: the method's
    evaluation (its seeds are trial_seed(run.seed, phase, k));
    passer_back_steps: the steps a passer backs off after its pass before
    it stops (0: it plays on)."""

    def __init__(self, run, method):
        self._cpp = _cvarl.Team(run.path, method)
        self.method = method
        names = _cvarl.Env(run.config, "sim", 0).robot_names
        self.possible_agents = list(names)
        self.agents = {a: Agent(self, i, a) for i, a in enumerate(names)}
        self.world = self._cpp.world
        self.phase = self._cpp.phase
        self.trials = self._cpp.trials
        self.passer_back_steps = self._cpp.passer_back_steps

    def reset(self, seed=0):
        """Trial start: the engine seeded with `seed`, empty histories."""
        self._cpp.reset(int(seed))

    def act(self, observations, state=None, infos=None):
        """observations: dict robot -> observation row (SoccerEnv's); state:
        SoccerEnv.world_state() (read by the true_state method only); infos: those
        of the step (or reset) that gave the observations, whose events tell the
        real world's passer that it has passed (it backs off, then stops).
        Returns a dict robot -> action index."""
        try:
            rows = np.stack([np.asarray(observations[a], dtype=np.float64)
                             for a in self.possible_agents])
        except KeyError as exc:
            raise ValueError(f"observations: no observation for {exc.args[0]!r}") from None
        passed = False
        if infos:
            events = next(iter(infos.values())).get("events")
            passed = bool(events and events.get("pass"))
        actions = self._cpp.act_all(rows, state, passed)
        return {a: int(actions[i]) for i, a in enumerate(self.possible_agents)}


class Agent:
    """One learned robot: act(observation) updates its state (the CVA estimators
    of its models, for "cva") and returns its greedy action, held until its
    discrete state changes (or max_hold steps). reset() at a trial's start
    resets the whole team. A real-world passer learns of its pass, and backs
    off, only through Team.act's infos."""

    def __init__(self, team, index, name):
        self._team, self.index, self.name = team, index, name

    def reset(self, seed=0):
        self._team.reset(seed)

    def act(self, observation, state=None):
        return int(self._team._cpp.act_one(self.index, np.asarray(observation, dtype=np.float64),
                                            state))

    @property
    def state_vector(self):
        """The state the agent decided on last (its source's state)."""
        return self._team._cpp.state_vector(self.index)

    def __repr__(self):
        return f"Agent({self.name!r}: {self._team._cpp.describe(self.index)})"


class StateObservationEnv:
    """A SoccerEnv whose observations are the robots' states of a run's method
    (for "cva" the CVA decision states of the run's models, docs/learning.md)
    instead of the camera features, which infos[agent]["features"] keeps.
    The parallel API of SoccerEnv; ``Run.state_env(method)`` makes one."""

    def __init__(self, run, method="cva", env=None):
        self.env = env if env is not None else run.env()
        self._cpp = _cvarl.Team(run.path, method)
        self.possible_agents = self.env.possible_agents
        self.metadata = self.env.metadata
        from . import spaces
        self._spaces = {a: spaces.box(-np.inf, np.inf, (self._cpp.state_size(i),))
                        for i, a in enumerate(self.possible_agents)}

    @property
    def agents(self):
        return self.env.agents

    def observation_space(self, agent):
        return self._spaces[agent]

    def action_space(self, agent):
        return self.env.action_space(agent)

    def _states(self, obs, infos):
        world = self.env.world_state()
        out = {}
        for i, a in enumerate(self.possible_agents):
            out[a] = self._cpp.observe(i, obs[a], world)
            infos.setdefault(a, {})["features"] = obs[a]
        return out

    def reset(self, seed=None, options=None):
        obs, infos = self.env.reset(seed=seed, options=options)
        self._cpp.reset(self.env.episode_seed)
        return self._states(obs, infos), infos

    def step(self, actions):
        if not self.env.agents:
            raise ValueError("step: no episode is running (call reset first, or again after "
                             "the episode ended)")
        for i, a in enumerate(self.possible_agents):
            if a in actions:
                self._cpp.commit(i, int(actions[a]))
        obs, rewards, terms, truncs, infos = self.env.step(actions)
        return self._states(obs, infos), rewards, terms, truncs, infos

    def render(self):
        return self.env.render()

    def close(self):
        self.env.close()
