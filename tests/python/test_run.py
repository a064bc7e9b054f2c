"""cvarl.load_run: a run's models and agents, and its simulation evaluation
played again in SoccerEnv with the learned agents."""
import numpy as np
import pytest

import cvarl


@pytest.fixture(scope="module")
def run(tiny_run):
    return cvarl.load_run(tiny_run)


def test_results_and_models(run, tiny_run):
    assert run.seed == 2
    assert run.methods == ["cva", "raw", "true_state", "random"]
    assert len(run.results["table1"]) == len(run.models)
    for row in run.results["table1"]:
        model = run.models[f"{row['observer']}_{row['target']}_simulation"]
        assert (model.l, model.n) == (row["l"], row["n"])
        path = tiny_run / "models" / f"{row['observer']}_{row['target']}_simulation.json"
        assert model.to_json() == path.read_text()


@pytest.mark.parametrize("method", ["cva", "raw", "true_state", "random"])
def test_playing_the_evaluation_seeds_gives_the_runs_figures(run, method):
    ref = run.results["evaluation"]["sim"] if method == "cva" else \
        run.results["comparison"][method]
    got = run.evaluate(method)
    assert got == {k: ref[k] for k in got}
    assert got["trials"] == 20 and 0 < got["avg_steps"] <= 500


def test_agents_act_on_observations(run):
    team = run.team("cva")
    env = run.env()
    seed = run.trial_seed(0)
    obs, _ = env.reset(options={"episode_seed": seed})
    team.reset(seed)
    shooter = team.agents["shooter"]
    actions = team.act(obs)
    assert set(actions) == {"passer", "shooter"} and all(0 <= a < 7 for a in actions.values())
    # The shooter's state: up to 3 CVA axes and a visibility entry per modelled target.
    dims = sum(min(m.n, 3) + 1 for k, m in run.models.items() if k.startswith("shooter_"))
    assert shooter.state_vector.shape == (dims,) and dims >= 6
    assert "modular" in repr(shooter)
    for _ in range(20):
        obs, *_ = env.step({"passer": team.agents["passer"].act(obs["passer"]),
                            "shooter": shooter.act(obs["shooter"])})
    with pytest.raises(ValueError, match=r"observation: expected shape \(23\)"):
        shooter.act(np.zeros(5))
    with pytest.raises(ValueError, match="no observation for 'shooter'"):
        team.act({"passer": obs["passer"]})


def test_bad_run_directories(tmp_path, run):
    with pytest.raises(ValueError, match="results.json: cannot read .*not a run directory"):
        cvarl.load_run(tmp_path)
    with pytest.raises(ValueError, match='"ppo" is not a method'):
        run.team("ppo")


def test_state_observations_are_the_agents_states(run):
    """The states StateObservationEnv gives are those the agents decide on."""
    env = run.state_env("cva")
    team = run.team("cva")
    seed = run.trial_seed(3)
    states, infos = env.reset(options={"episode_seed": seed})
    team.reset(seed)
    for _ in range(40):
        if not env.agents:
            break
        features = {a: infos[a]["features"] for a in env.agents}
        actions = team.act(features)
        for a in env.agents:
            np.testing.assert_array_equal(states[a], team.agents[a].state_vector)
            assert env.observation_space(a).shape == states[a].shape
        states, _, _, _, infos = env.step(actions)
    assert states["shooter"].shape != infos["shooter"]["features"].shape
