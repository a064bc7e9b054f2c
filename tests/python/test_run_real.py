"""cvarl.load_run on a run with the real world: its before and after trials
played again in SoccerEnv(world="real") with the real phase's robots."""
import json

import pytest

import cvarl


@pytest.fixture(scope="module")
def run(tiny_real_run):
    return cvarl.load_run(tiny_real_run)


def test_real_methods_and_their_trials(run):
    assert run.methods == ["cva", "real_before", "real"]
    assert {k.rsplit("_", 1)[1] for k in run.models} == {"simulation", "real"}
    after, before = run.team("real"), run.team("real_before")
    assert (after.world, after.trials, before.world, before.trials) == ("real", 3, "real", 4)
    assert after.phase != before.phase != cvarl.run.EVALUATION_PHASE
    assert "modular" in repr(after.agents["shooter"])


@pytest.mark.parametrize("method, column", [("real", "after"), ("real_before", "before")])
def test_playing_the_real_trials_gives_the_runs_figures(run, method, column):
    ref = run.results["table2"][column]
    got = run.evaluate(method)
    assert got == {k: ref[k] for k in got}
    assert 0 < got["avg_steps"] <= 150


def test_the_after_trials_follow_the_runs_replays(run, tiny_real_run):
    """Every step's poses and ball of after trials 0 and 1 equal
    replays/real_after_<k>.json, which the program recorded."""
    team, env = run.team("real"), run.env("real")
    for k in range(2):
        recorded = json.loads((tiny_real_run / "replays" / f"real_after_{k}.json").read_text())
        seed = run.trial_seed(k, team.phase)
        obs, infos = env.reset(options={"episode_seed": seed})
        team.reset(seed)
        steps = []
        while env.agents:
            w = env.world_state()
            steps.append({"robots": [list(r[:3]) for r in w["robots"]], "ball": list(w["ball"][:2])})
            obs, _, _, _, infos = env.step(team.act(obs, w, infos))
        assert len(steps) == len(recorded["steps"]) > 0
        assert steps == [{"robots": s["robots"], "ball": s["ball"]} for s in recorded["steps"]]


def test_the_passer_backs_off_then_stops_after_its_pass(run):
    team, env = run.team("real"), run.env("real")
    back = team.passer_back_steps
    assert back > 0
    for k in range(team.trials):
        seed = run.trial_seed(k, team.phase)
        obs, infos = env.reset(options={"episode_seed": seed})
        team.reset(seed)
        passed, after_pass = False, []
        while env.agents:
            actions = team.act(obs, env.world_state(), infos)
            if passed:
                after_pass.append(actions["passer"])
            obs, _, _, _, infos = env.step(actions)
            passed = passed or infos["passer"]["events"]["pass"]
        if after_pass:
            n = len(after_pass)
            assert after_pass == [4] * min(n, back) + [0] * max(0, n - back)
            return
    pytest.fail("no after trial had a step after its pass")


@pytest.mark.parametrize("method, column", [("real", "after"), ("real_before", "before")])
def test_with_transfer_mode_the_real_models_make_the_state(tiny_mode_run, method, column):
    run = cvarl.load_run(tiny_mode_run)
    assert run.results["table2"]["transfer"] == "mode"
    ref = run.results["table2"][column]
    got = run.evaluate(method)
    assert got == {k: ref[k] for k in got}
    # The after robots' states: the CVA axes of the re-identified models.
    team = run.team(method)
    dims = sum(min(m.n, 3) + 1 for k, m in run.models.items()
               if k.startswith("shooter_") and k.endswith("_" + ("real" if method == "real"
                                                                 else "simulation")))
    assert team._cpp.state_size(1) == dims


def test_a_simulation_run_has_no_real_robots(tiny_run):
    run = cvarl.load_run(tiny_run)
    assert "real" not in run.methods
    with pytest.raises(ValueError, match=r'method "real": .*--world both'):
        run.evaluate("real")
    with pytest.raises(ValueError, match="world: 'mars' is not 'sim' or 'real'"):
        run.env("mars")
