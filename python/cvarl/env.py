"""The soccer worlds as multi-agent environments (PettingZoo's parallel API).

    env = SoccerEnv(world="sim")
    obs, infos = env.reset(seed=1)
    while env.agents:
        actions = {a: env.action_space(a).sample() for a in env.agents}
        obs, rewards, terminations, truncations, infos = env.step(actions)

An agent is a robot, named as in the config (``passer``, ``shooter``). Its
observation is its camera's features as one float64 row: per target (ball,
goal, then every other robot) the features of docs/world.md then the
visibility (1 or 0), the columns ``cvarl simulate`` writes for that robot
(``observation_names(agent)``). Its action is an index 0..6 into
``ACTIONS`` ((v, phi) pairs: stop, forward, forward left, forward right,
backward, backward left, backward right).

Seeds: ``reset(seed=S)`` starts episode 0 of S and every later ``reset()``
the next episode; episode k has the world seed mix_seed(S * 1000003 + k),
that of ``cvarl simulate --seed S``'s episode k (``infos[agent]["episode_seed"]``).
``reset(options={"episode_seed": s})`` plays the world seed s itself.
"""
import os

import numpy as np

from . import _cvarl
from . import spaces as _spaces

__all__ = ["SoccerEnv", "SingleAgentEnv", "VectorSoccerEnv", "ACTIONS", "EVENTS",
           "RandomHoldPolicy", "DEFAULT_CONFIG", "episode_seed"]

ACTIONS = tuple(_cvarl.actions())
EVENTS = ("goal", "pass", "clean_pass", "collision", "ball_out")
DEFAULT_CONFIG = os.path.join(_cvarl.source_dir, "configs", "paper.toml")
_MASK = np.iinfo(np.uint64).max


def episode_seed(seed, episode):
    """The world seed of episode `episode` of `seed` (``cvarl simulate``'s)."""
    return _cvarl.mix_seed((int(seed) * 1000003 + int(episode)) & int(_MASK))


def events_of(bits):
    """The event names set in an event bit mask (VectorSoccerEnv's infos)."""
    return {name: bool(int(bits) >> i & 1) for i, name in enumerate(EVENTS)}


class RandomHoldPolicy:
    """The random behaviour of ``cvarl simulate``: every robot holds a uniformly
    drawn action for 1..max_hold steps. act() returns one index per robot."""

    def __init__(self, num_robots, seed=0, max_hold=10):
        self._cpp = _cvarl.RandomHoldPolicy(int(num_robots), int(seed), int(max_hold))

    def reset(self, seed):
        self._cpp.reset(int(seed))

    def act(self):
        return self._cpp.act()


class SoccerEnv:
    """One soccer world with the PettingZoo parallel API.

    config: a TOML config (default configs/paper.toml of the source tree);
    world: "sim" (the kinematic simulation with the analytic camera, the world
    of ``cvarl simulate``) or "real" (MuJoCo physics with rendered cameras and
    OpenCV features, the protocol's real environment); seed: the first
    reset's seed when reset() is given none (and the real world's robot
    differences); render_mode: None or "rgb_array"; camera (sim only): "all"
    (every target, ``cvarl simulate``'s) or "experiment" (the protocol's: a
    target no robot's state reads, the passer's goal, is reported out of view);
    scripted_keepers: robots whose role is goalkeeper play the scripted keeper
    of ``cvarl simulate`` (env/keeper_policy.h): their actions may be left out
    of step()'s dict and are replaced, infos[keeper]["action"] is the one played.
    """

    metadata = {"name": "cvarl_soccer_v0", "render_modes": ["rgb_array"], "is_parallelizable": True}

    def __init__(self, config=None, world="sim", seed=None, render_mode=None, camera="all",
                 scripted_keepers=True):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode: {render_mode!r} is not None or 'rgb_array'")
        if camera not in ("all", "experiment") or (camera == "experiment" and world != "sim"):
            raise ValueError(f"camera: {camera!r} is not 'all' or (in the simulation) "
                             f"'experiment'")
        self.config = str(config) if config is not None else DEFAULT_CONFIG
        self.world = world
        self.render_mode = render_mode
        self._seed = seed
        self._cpp = _cvarl.Env(self.config, world, int(seed or 0),
                               experiment_camera=camera == "experiment",
                               scripted_keepers=bool(scripted_keepers))
        self.possible_agents = list(self._cpp.robot_names)
        self.roles = dict(zip(self.possible_agents, self._cpp.robot_roles))
        # The scripted keepers: (index, name) of each robot the keeper policy plays.
        self._keepers = [(i, a) for i, a in enumerate(self.possible_agents)
                         if self._cpp.scripted_keepers and self.roles[a] == "goalkeeper"]
        self.agents = []
        self._index = {a: i for i, a in enumerate(self.possible_agents)}
        self._actions = np.zeros(len(self.possible_agents), dtype=np.int64)
        self._episode = 0
        self._base = None
        size = self._cpp.observation_size
        self._names = [self._cpp.observation_names(i) for i in range(len(self.possible_agents))]
        low = np.array([0.0 if n.endswith(".visible") else -np.inf for n in self._names[0]])
        high = np.array([1.0 if n.endswith(".visible") else np.inf for n in self._names[0]])
        self._obs_space = _spaces.box(low, high, (size,))
        self._act_space = _spaces.discrete(len(ACTIONS))
        self.state_space = _spaces.box(-np.inf, np.inf, (5 * len(self.possible_agents) + 4,))
        self.episode_seed = None

    @property
    def num_agents(self):
        return len(self.agents)

    @property
    def max_num_agents(self):
        return len(self.possible_agents)

    def observation_space(self, agent):
        """Box of the agent's observation row (visibility entries in [0, 1])."""
        self._agent_index(agent)
        return self._obs_space

    def action_space(self, agent):
        """Discrete(7): indices into ACTIONS."""
        self._agent_index(agent)
        return self._act_space

    def observation_names(self, agent):
        """Names of the entries of the agent's observation ("ball.cx", ..., "goal.visible")."""
        return list(self._names[self._agent_index(agent)])

    def _agent_index(self, agent):
        try:
            return self._index[agent]
        except KeyError:
            raise ValueError(f"agent {agent!r} is not one of {self.possible_agents}") from None

    def _obs_dict(self, rows):
        return {a: rows[i] for i, a in enumerate(self.possible_agents)}

    def reset(self, seed=None, options=None):
        """Starts an episode; returns (observations, infos), dicts keyed by agent."""
        options = options or {}
        unknown = set(options) - {"episode_seed"}
        if unknown:
            raise ValueError(f"options: unknown keys {sorted(unknown)} (known: episode_seed)")
        if seed is not None:
            self._base, self._episode = int(seed), 0
        elif self._base is None:
            self._base = int(self._seed) if self._seed is not None else \
                int(np.random.SeedSequence().entropy) & int(_MASK)
            self._episode = 0
        if "episode_seed" in options:
            s = int(options["episode_seed"])
            if not 0 <= s <= int(_MASK):
                raise ValueError(f"options: episode_seed {s} is not in 0 .. 2**64 - 1")
        else:
            s = episode_seed(self._base, self._episode)
            self._episode += 1
        self.episode_seed = s
        rows = self._cpp.reset(s)
        self.agents = list(self.possible_agents)
        infos = {a: {"episode_seed": s} for a in self.agents}
        return self._obs_dict(rows), infos

    def step(self, actions):
        """One control step (0.1 s) under `actions`, a dict agent -> action index.
        Returns (observations, rewards, terminations, truncations, infos).
        terminations: a goal or the ball out; truncations: the step limit.
        Once either is true the episode is over: agents is empty until reset().
        infos[agent]: "events" (goal, pass, clean_pass, collision, ball_out),
        "reward_task" and "reward_collision" (the reward split by origin)."""
        if not self.agents:
            raise ValueError("step: no episode is running (call reset first, or again after "
                             "the episode ended)")
        if not isinstance(actions, dict):
            raise ValueError(f"actions: expected a dict agent -> action index, got "
                             f"{type(actions).__name__}")
        scripted = self._keepers and {name for _, name in self._keepers}
        if len(actions) != len(self.possible_agents) or set(actions) != set(self.agents):
            missing = [a for a in self.agents if a not in actions and
                       not (scripted and a in scripted)]
            extra = [a for a in actions if a not in self._index]
            if missing or extra:
                raise ValueError(f"actions: one per agent {self.agents} needed"
                                 + (f"; missing {missing}" if missing else "")
                                 + (f"; unknown {extra}" if extra else ""))
        a = self._actions
        for name, i in self._index.items():
            a[i] = actions.get(name, 0)
        rows, rewards, terminated, truncated, bits = self._cpp.step(a)
        events = events_of(bits)
        obs, rew, term, trunc, infos = {}, {}, {}, {}, {}
        for i, name in enumerate(self.possible_agents):
            obs[name] = rows[i]
            rew[name] = float(rewards[i, 0] + rewards[i, 1])
            term[name] = bool(terminated)
            trunc[name] = bool(truncated)
            infos[name] = {"events": events, "reward_task": float(rewards[i, 0]),
                           "reward_collision": float(rewards[i, 1])}
        for i, name in self._keepers:
            infos[name]["action"] = int(self._cpp.played(i))
        if terminated or truncated:
            self.agents = []
        return obs, rew, term, trunc, infos

    def state(self):
        """The global state (PettingZoo's state()): per robot x, y, theta, speed,
        steer, then the ball's x, y, vx, vy, as one float64 array (state_space)."""
        w = self._cpp.state()
        return np.array([v for r in w["robots"] for v in r] + list(w["ball"]), dtype=np.float64)

    def world_state(self):
        """The true world state as a dict: robots [(x, y, theta, speed, steer)],
        ball (x, y, vx, vy), step (SI units, the field frame of docs/world.md)."""
        return self._cpp.state()

    @property
    def trajectory_hash(self):
        """FNV-1a hash of every world state from the episode's start (world/trajectory_hash.h)."""
        return self._cpp.hash

    def render(self):
        """The top view as an H x W x 3 uint8 RGB array (None without render_mode)."""
        if self.render_mode is None:
            return None
        from .render import top_view
        return top_view(self._cpp.field, self._cpp.state())

    def camera_frames(self):
        """The real world's last camera frame of every agent (H x W x 3 uint8 RGB,
        the image its features were segmented from); an empty dict in the simulation."""
        frames = {}
        for i, a in enumerate(self.possible_agents):
            img = self._cpp.camera_image(i)
            if img is not None:
                frames[a] = img
        return frames

    def close(self):
        pass


class SingleAgentEnv:
    """One robot of a SoccerEnv as a Gymnasium-style environment; the others
    act by `policies` (a dict agent -> callable(observation) -> action index;
    default: standing still, action 0)."""

    def __init__(self, env, agent, policies=None):
        self.env = env
        self.agent = agent
        env._agent_index(agent)
        self.policies = dict(policies or {})
        for other in self.policies:
            env._agent_index(other)
        self.observation_space = env.observation_space(agent)
        self.action_space = env.action_space(agent)
        self.metadata = env.metadata
        self.render_mode = env.render_mode
        self._obs = None

    def render(self):
        return self.env.render()

    def close(self):
        self.env.close()

    def reset(self, seed=None, options=None):
        """Returns (observation, info) of the robot."""
        self._obs, infos = self.env.reset(seed=seed, options=options)
        return self._obs[self.agent], infos[self.agent]

    def step(self, action):
        """Returns (observation, reward, terminated, truncated, info)."""
        actions = {}
        for a in self.env.agents:
            if a == self.agent:
                actions[a] = action
            else:
                policy = self.policies.get(a)
                actions[a] = policy(self._obs[a]) if policy is not None else 0
        self._obs, rew, term, trunc, infos = self.env.step(actions)
        a = self.agent
        return self._obs[a], rew[a], term[a], trunc[a], infos[a]


class VectorSoccerEnv:
    """num_envs simulated worlds stepped together in C++ on batched arrays.

    step(actions) takes an int array (num_envs, num_robots) of action indices
    (robots in possible_agents order) and returns (observations
    (num_envs, num_robots, observation_size), rewards (num_envs, num_robots),
    terminations (num_envs,), truncations (num_envs,), infos). A world whose
    episode ends is reset at once (its observation row is the next episode's
    first; infos["final_observation"] holds the last one when any ended);
    infos["events"] is an int array of event bits (EVENTS order; events_of()).
    World i's episode k has the seed episode_seed(seed + i, k).
    """

    def __init__(self, num_envs, config=None, seed=0):
        self.config = str(config) if config is not None else DEFAULT_CONFIG
        self._cpp = _cvarl.VectorEnv(int(num_envs), self.config, int(seed))
        self.num_envs = self._cpp.num_envs
        names = _cvarl.Env(self.config, "sim", 0).robot_names
        self.possible_agents = list(names)
        size = self._cpp.observation_size
        self.single_observation_space = _spaces.box(-np.inf, np.inf, (len(names), size))
        self.single_action_space = _spaces.discrete(len(ACTIONS))

    def reset(self, seed=None, options=None):
        """Every world's first episode (of `seed`, if given); returns (observations, infos)."""
        if options:
            raise ValueError(f"options: unknown keys {sorted(options)}")
        return self._cpp.reset(None if seed is None else int(seed)), {}

    def step(self, actions):
        obs, rewards, term, trunc, events = self._cpp.step(actions)
        infos = {"events": events}
        if term.any() or trunc.any():
            infos["final_observation"] = self._cpp.final_observations()
        return obs, rewards, term, trunc, infos

    def close(self):
        pass
