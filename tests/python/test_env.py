"""SoccerEnv and VectorSoccerEnv: the trajectories of `cvarl simulate` for the
same seed, and the PettingZoo parallel API's conventions (types, keys,
seeding, termination vs truncation)."""
import hashlib

import numpy as np
import pytest

import cvarl
from cvarl.env import (ACTIONS, RandomHoldPolicy, SingleAgentEnv, SoccerEnv, VectorSoccerEnv,
                       episode_seed)


def fixed(v):
    return "0.000000" if abs(v) < 5e-7 else f"{v:.6f}"


def simulate_csv(seed, episodes, config=None, scripted_keepers=True):
    """`cvarl simulate --seed S --episodes E`'s file, played through SoccerEnv."""
    env = SoccerEnv(config, world="sim", scripted_keepers=scripted_keepers)
    names = env.possible_agents
    header = ["episode", "t"]
    header += [f"{a}.u_{k}" for a in names for k in ("v", "phi")]
    header += [f"{a}.{n}" for a in names for n in env.observation_names(a)]
    lines = [",".join(header)]
    policy = RandomHoldPolicy(len(names))
    env.reset(seed=seed)  # episode 0 of seed; each reset() below the next
    for e in range(episodes):
        obs, infos = env.reset(seed=seed) if e == 0 else env.reset()
        policy.reset(cvarl.mix_seed(infos[names[0]]["episode_seed"]))
        t = 0
        while env.agents:
            a = policy.act()
            features = []
            for name in names:
                o = obs[name]
                features += [str(int(x)) if n.endswith(".visible") else fixed(x)
                             for x, n in zip(o, env.observation_names(name))]
            obs, _, _, _, infos = env.step({n: int(a[i]) for i, n in enumerate(names)})
            played = [infos[n].get("action", int(a[i])) for i, n in enumerate(names)]
            row = [str(e), str(t)] + [str(ACTIONS[k][j]) for k in played for j in (0, 1)]
            lines.append(",".join(row + features))
            t += 1
    return ("\n".join(lines) + "\n").encode()


def keeper_config(path):
    """configs/paper.toml with a goalkeeper on its line in front of the goal."""
    with open(cvarl.env.DEFAULT_CONFIG) as f:
        text = f.read()
    path.write_text(text + '\n[[world.robots]]\nname = "keeper"\nrole = "goalkeeper"\n'
                    'top_speed = 0.3\ncolour = [0.8, 0.1, 0.1]\n'
                    'start = { x = 1.7, y = 0.0, theta = 1.5708 }\n')
    return path


def test_same_trajectory_as_cvarl_simulate(cli, tmp_path):
    path = tmp_path / "sim.csv"
    cli("simulate", "--seed", 7, "--episodes", 3, "--out", path)
    mine = simulate_csv(7, 3)
    assert mine.count(b"\n") > 100
    assert hashlib.sha256(mine).hexdigest() == hashlib.sha256(path.read_bytes()).hexdigest()


def test_goalkeepers_play_the_scripted_keeper_as_in_cvarl_simulate(cli, tmp_path):
    config = keeper_config(tmp_path / "keeper.toml")
    path = tmp_path / "keeper.csv"
    cli("simulate", "--config", config, "--seed", 5, "--episodes", 2, "--out", path)
    mine = simulate_csv(5, 2, config)
    assert mine.count(b"\n") > 100 and b"keeper.u_v" in mine.split(b"\n")[0]
    assert mine == path.read_bytes()
    # Without the script the keeper plays the random actions it is given.
    assert simulate_csv(5, 2, config, scripted_keepers=False) != mine


def test_a_scripted_keepers_action_may_be_left_out(tmp_path):
    env = SoccerEnv(keeper_config(tmp_path / "keeper.toml"))
    assert env.roles["keeper"] == "goalkeeper"
    env.reset(seed=2)
    _, _, _, _, infos = env.step({"passer": 1, "shooter": 1})
    assert 0 <= infos["keeper"]["action"] < 7 and "action" not in infos["shooter"]
    with pytest.raises(ValueError, match=r"missing \['shooter'\]"):
        env.step({"passer": 1})
    free = SoccerEnv(keeper_config(tmp_path / "keeper.toml"), scripted_keepers=False)
    free.reset(seed=2)
    with pytest.raises(ValueError, match=r"missing \['keeper'\]"):
        free.step({"passer": 1, "shooter": 1})


def play(env, seed, steps, rng_seed=0):
    rng = np.random.default_rng(rng_seed)
    env.reset(seed=seed)
    for _ in range(steps):
        if not env.agents:
            break
        env.step({a: int(rng.integers(7)) for a in env.agents})
    return env.trajectory_hash


def test_seed_gives_the_trajectory_hash():
    env = SoccerEnv()
    assert play(env, 11, 200) == play(SoccerEnv(), 11, 200)
    assert play(env, 11, 200) != play(env, 12, 200)
    assert play(env, 11, 200) != play(env, 11, 200, rng_seed=1)


def test_parallel_api_types_and_keys():
    env = SoccerEnv()
    assert env.agents == []
    assert env.possible_agents == ["passer", "shooter"]
    obs, infos = env.reset(seed=3)
    assert env.agents == env.possible_agents
    assert set(obs) == set(infos) == set(env.agents)
    for a in env.agents:
        assert obs[a].dtype == np.float64 and obs[a].shape == env.observation_space(a).shape
        assert env.observation_space(a).contains(obs[a])
        assert env.action_space(a).n == 7
    out = env.step({a: 1 for a in env.agents})
    assert len(out) == 5
    for d in out:
        assert set(d) == set(env.possible_agents)
    _, rewards, terms, truncs, infos = out
    assert all(isinstance(r, float) for r in rewards.values())
    assert all(isinstance(x, bool) for x in [*terms.values(), *truncs.values()])
    assert env.observation_space("passer") is env.observation_space("passer")
    assert set(infos["passer"]["events"]) == {"goal", "pass", "clean_pass", "collision",
                                              "ball_out"}


def test_truncation_at_the_step_limit_is_not_termination():
    env = SoccerEnv()
    env.reset(seed=5)
    steps, done = 0, None
    while env.agents:
        _, _, terms, truncs, _ = env.step({a: 0 for a in env.agents})  # everyone stands still
        steps += 1
        done = (terms, truncs)
    assert steps == 500
    assert not any(done[0].values()) and all(done[1].values())
    with pytest.raises(ValueError, match="no episode is running"):
        env.step({"passer": 0, "shooter": 0})


def test_a_goal_terminates():
    env = SoccerEnv()
    for seed in range(40):
        env.reset(seed=seed)
        while env.agents:
            _, rewards, terms, truncs, infos = env.step({a: 1 for a in env.agents})
        if infos["shooter"]["events"]["goal"]:
            break
    else:
        pytest.fail("no goal in 40 episodes of driving forward")
    assert all(terms.values()) and not any(truncs.values())
    assert rewards["shooter"] == pytest.approx(infos["shooter"]["reward_task"]
                                               + infos["shooter"]["reward_collision"])


def test_reset_seeding():
    env = SoccerEnv()
    first, i0 = env.reset(seed=9)
    second, i1 = env.reset()
    assert i0["passer"]["episode_seed"] == episode_seed(9, 0)
    assert i1["passer"]["episode_seed"] == episode_seed(9, 1)
    again, _ = env.reset(seed=9)
    np.testing.assert_array_equal(first["shooter"], again["shooter"])
    direct, _ = env.reset(options={"episode_seed": episode_seed(9, 1)})
    np.testing.assert_array_equal(second["shooter"], direct["shooter"])


def test_bad_inputs_raise_one_line_value_errors():
    env = SoccerEnv()
    env.reset(seed=1)
    cases = [({"passer": 0}, "missing ['shooter']"),
             ({"passer": 0, "shooter": 9}, "action of robot 1: 9 is not an action index 0..6"),
             ({"passer": 0, "shooter": 0, "keeper": 0}, "unknown ['keeper']"),
             ([0, 0], "expected a dict")]
    for actions, message in cases:
        with pytest.raises(ValueError) as exc:
            env.step(actions)
        assert message in str(exc.value) and "\n" not in str(exc.value)
    with pytest.raises(ValueError, match='"moon" is not a world'):
        SoccerEnv(world="moon")
    with pytest.raises(ValueError, match="nosuch.toml"):
        SoccerEnv(config="nosuch.toml")
    with pytest.raises(ValueError, match="agent 'keeper' is not one of"):
        env.observation_space("keeper")
    with pytest.raises(ValueError, match="episode_seed -1 is not in"):
        env.reset(options={"episode_seed": -1})


def test_plain_spaces_without_gymnasium():
    if cvarl.spaces.HAVE_GYMNASIUM:
        space = cvarl.spaces.discrete(7, plain=True)
    else:
        space = SoccerEnv().action_space("passer")
    assert isinstance(space, cvarl.spaces.Discrete) and space.n == 7
    assert space.contains(6) and not space.contains(7)
    box = cvarl.spaces.box(0.0, 1.0, (3,), plain=True)
    assert box.contains(np.array([0.0, 0.5, 1.0])) and not box.contains(np.array([0, 2.0, 0]))
    assert box.contains(box.sample(np.random.default_rng(0)))


def test_render_draws_the_ball_where_it_is():
    env = SoccerEnv(render_mode="rgb_array")
    env.reset(seed=2)
    img = env.render()
    assert img.dtype == np.uint8 and img.ndim == 3 and img.shape[2] == 3
    bx, by = env.world_state()["ball"][:2]
    assert env.state().shape == env.state_space.shape == (14,)
    assert env.state()[10] == bx
    field = env._cpp.field
    col = int((bx + field["length"] / 2 + 0.2) * 80)
    row = int((field["width"] / 2 + 0.2 - by) * 80)
    assert tuple(img[row, col]) == (255, 140, 0)
    assert SoccerEnv().render() is None


def test_single_agent_wrapper_matches_the_parallel_env():
    env = SoccerEnv()
    single = SingleAgentEnv(SoccerEnv(), "shooter", {"passer": lambda obs: 1})
    obs, _ = single.reset(seed=4)
    ref, _ = env.reset(seed=4)
    for t in range(30):
        o, r, term, trunc, info = single.step(2)
        ref_o, *_ = env.step({"passer": 1, "shooter": 2})
        np.testing.assert_array_equal(o, ref_o["shooter"])
        if term or trunc:
            break
    assert single.env.trajectory_hash == env.trajectory_hash


def test_vector_env_worlds_are_the_single_envs():
    n, seed = 4, 20
    vec = VectorSoccerEnv(n, seed=seed)
    obs, _ = vec.reset()
    assert obs.shape == (n, 2, 23)
    singles = [SoccerEnv() for _ in range(n)]
    for i, s in enumerate(singles):
        o, _ = s.reset(options={"episode_seed": episode_seed(seed + i, 0)})
        np.testing.assert_array_equal(obs[i, 1], o["shooter"])
    rng = np.random.default_rng(5)
    for t in range(60):
        a = rng.integers(0, 7, size=(n, 2))
        obs, rewards, term, trunc, infos = vec.step(a)
        for i, s in enumerate(singles):
            if not s.agents:
                continue
            o, r, te, tr, _ = s.step({"passer": int(a[i, 0]), "shooter": int(a[i, 1])})
            if te["passer"] or tr["passer"]:
                np.testing.assert_array_equal(infos["final_observation"][i, 0], o["passer"])
            else:
                np.testing.assert_array_equal(obs[i, 0], o["passer"])
                assert rewards[i, 1] == r["shooter"]
            assert term[i] == te["passer"]
    with pytest.raises(ValueError, match=r"expected shape \(4, 2\).*got \(4, 3\)"):
        vec.step(np.zeros((4, 3), dtype=int))


def test_vector_env_resets_a_finished_world_with_its_next_episode():
    vec = VectorSoccerEnv(2, seed=30)
    vec.reset()
    for _ in range(500):  # standing still: truncated at the step limit
        obs, _, term, trunc, infos = vec.step(np.zeros((2, 2), dtype=int))
    assert trunc.all() and not term.any() and "final_observation" in infos
    s = SoccerEnv()
    o, _ = s.reset(options={"episode_seed": episode_seed(31, 1)})
    np.testing.assert_array_equal(obs[1, 0], o["passer"])


def test_real_world_is_seeded_and_shows_its_camera_frames():
    hashes = []
    for _ in range(2):
        env = SoccerEnv(world="real", seed=1)
        obs, _ = env.reset(seed=1)
        for t in range(15):
            obs, *_ = env.step({"passer": 1, "shooter": 2})
        hashes.append(env.trajectory_hash)
    assert hashes[0] == hashes[1]
    frames = env.camera_frames()
    assert set(frames) == {"passer", "shooter"}
    assert frames["shooter"].shape == (120, 160, 3) and frames["shooter"].dtype == np.uint8
    assert frames["shooter"].std() > 5  # a scene, not a blank image
    assert SoccerEnv().camera_frames() == {}
