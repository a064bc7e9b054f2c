"""cvarl.identify on arrays against `cvarl identify` and `cvarl predict` on
the same data."""
import json
import os

import numpy as np
import pytest

import cvarl

INPUTS = ["shooter.u_v", "shooter.u_phi"]
OUTPUTS = ["shooter.ball.cx", "shooter.ball.cy", "shooter.ball.w", "shooter.ball.h"]


def columns(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, i] for i, name in enumerate(header)}


def stack(cols, names):
    return np.column_stack([cols[n] for n in names])


@pytest.fixture(scope="module")
def both(cli, sim_csv, tmp_path_factory):
    """The CLI's JSON result and saved model, and Python's model, on the simulation data."""
    saved = tmp_path_factory.mktemp("cli") / "ball.json"
    r = cli("identify", "--data", sim_csv, "--inputs", ",".join(INPUTS), "--outputs",
            ",".join(OUTPUTS), "--episode-column", "episode", "--max-lag", 6, "--json",
            "--save", saved)
    c = columns(sim_csv)
    model = cvarl.identify(stack(c, INPUTS), stack(c, OUTPUTS), episodes=c["episode"], max_lag=6,
                           input_names=INPUTS, output_names=OUTPUTS)
    return json.loads(r.stdout), saved, model


def test_identify_equals_the_command_line(both):
    out, saved, model = both
    assert (model.l, model.n) == (out["chosen"]["l"], out["chosen"]["n"])
    assert model.n >= 2
    assert model.samples == out["samples"]
    assert model.log_det_R == pytest.approx(out["chosen"]["log_det_R"], rel=1e-10)
    assert model.aic == pytest.approx(out["chosen"]["aic"], rel=1e-10)
    assert [c["n"] for c in model.candidates] == [c["n"] for c in out["candidates"]]
    np.testing.assert_allclose([c["aic"] for c in model.candidates],
                               [c["aic"] for c in out["candidates"]], rtol=1e-10)
    np.testing.assert_allclose([c["aic"] for c in model.lags], [c["aic"] for c in out["lags"]],
                               rtol=1e-10)
    cli_model = cvarl.load_model(saved)
    for key in ("A", "B", "C", "D", "K", "R", "u_mean", "y_mean", "state_map"):
        np.testing.assert_allclose(getattr(model, key), getattr(cli_model, key), rtol=1e-8,
                                   atol=1e-10, err_msg=key)


def test_saved_model_is_the_command_lines_file(both, tmp_path):
    _, saved, model = both
    mine = tmp_path / "mine.json"
    model.save(mine)
    assert mine.read_bytes() == saved.read_bytes()
    again = tmp_path / "again.json"
    cvarl.load_model(mine).save(again)
    assert again.read_bytes() == mine.read_bytes()
    assert sorted(os.listdir(tmp_path)) == ["again.json", "mine.json"]


def test_errors_equal_cvarl_predict(cli, both, sim_csv):
    _, saved, model = both
    out = json.loads(cli("predict", "--model", saved, "--data", sim_csv, "--episode-column",
                         "episode", "--json").stdout)
    c = columns(sim_csv)
    e = model.errors(stack(c, INPUTS), stack(c, OUTPUTS), episodes=c["episode"])
    assert e["samples"] == out["samples"]
    np.testing.assert_allclose(e["one_step_mse"], out["one_step_mse"], rtol=1e-9)
    np.testing.assert_allclose(e["free_run_fit"], out["free_run_fit"], rtol=1e-9)
    assert e["one_step_fit_mean"] > e["free_run_fit_mean"]


def test_predict_and_simulate_give_the_scored_errors(sim_csv):
    c = columns(sim_csv)
    first = c["episode"] == 0
    u, y = stack(c, INPUTS)[first], stack(c, OUTPUTS)[first]
    model = cvarl.identify(u, y, max_lag=3, max_order=4)
    e = model.errors(u, y)
    np.testing.assert_allclose(((model.predict(u, y) - y) ** 2).mean(axis=0), e["one_step_mse"],
                               rtol=1e-9)
    np.testing.assert_allclose(((model.simulate(u, y) - y) ** 2).mean(axis=0), e["free_run_mse"],
                               rtol=1e-9)


def test_online_estimator_converges_to_the_one_step_predictor(sim_csv):
    c = columns(sim_csv)
    first = c["episode"] == 1
    u, y = stack(c, INPUTS)[first], stack(c, OUTPUTS)[first]
    model = cvarl.identify(u, y, max_lag=4)
    est = model.estimator()
    online = []
    for t in range(len(y)):
        x = est.state.copy()
        online.append(model.C @ x + model.D @ (u[t] - model.u_mean) + model.y_mean)
        est.observe(y[t])
        est.commit(u[t])
    late = slice(len(y) // 2, None)
    np.testing.assert_allclose(np.array(online)[late], model.predict(u, y)[late], atol=1e-6)
    with pytest.raises(ValueError, match="entries, the model has 4 outputs"):
        est.observe(np.zeros(3))


def test_daisy_dryer_equals_the_command_line(cli, tmp_path):
    path = os.path.join(cvarl.SOURCE_DIR, "tests", "data", "daisy", "dryer.csv")
    out = json.loads(cli("identify", "--data", path, "--inputs", "u_voltage", "--outputs",
                         "y_air_temp", "--json").stdout)
    c = columns(path)
    model = cvarl.identify(c["u_voltage"], c["y_air_temp"])
    assert (model.l, model.n) == (out["chosen"]["l"], out["chosen"]["n"])
    assert model.aic == pytest.approx(out["chosen"]["aic"], rel=1e-10)


def write_csv(path, u, y):
    with open(path, "w") as f:
        f.write("u1,y1\n")
        for a, b in zip(u, y):
            f.write(f"{a!r},{b!r}\n")


def cli_error(cli, path, *flags):
    r = cli("identify", "--data", path, "--inputs", "u1", "--outputs", "y1", *flags, check=False)
    assert r.returncode == 2
    assert r.stderr.count("\n") == 1
    return r.stderr


def test_nan_is_refused_like_the_csv_reader(cli, tmp_path):
    rng = np.random.default_rng(1)
    u, y = rng.standard_normal(200), rng.standard_normal(200)
    y[3] = np.nan
    write_csv(tmp_path / "nan.csv", u, y)
    err = cli_error(cli, tmp_path / "nan.csv")
    with pytest.raises(ValueError) as exc:
        cvarl.identify(u, y)
    assert str(exc.value) == "y: row 3: column 'y1': non-finite value 'nan'"
    assert err.endswith(": column 'y1': non-finite value 'nan'\n")


@pytest.mark.parametrize("rows,flags", [(30, ["--max-lag", "5"]), (200, [])])
def test_too_few_samples_and_constant_channels_give_the_clis_message(cli, tmp_path, rows, flags):
    rng = np.random.default_rng(2)
    u = rng.standard_normal(rows)
    y = np.full(rows, 0.5) if rows == 200 else rng.standard_normal(rows)  # constant / too short
    path = tmp_path / "bad.csv"
    write_csv(path, u, y)
    err = cli_error(cli, path, *flags, "--save", tmp_path / "m.json")
    max_lag = int(flags[1]) if flags else None
    with pytest.raises(ValueError) as exc:
        cvarl.identify(u, y, max_lag=max_lag)
    assert err == f"cvarl: error: {path}: {exc.value}\n"
    assert "\n" not in str(exc.value)
    assert not (tmp_path / "m.json").exists()


def test_wrong_shapes_raise_value_error():
    rng = np.random.default_rng(3)
    with pytest.raises(ValueError, match=r"u has 99 rows, y has 100"):
        cvarl.identify(rng.standard_normal(99), rng.standard_normal(100))
    with pytest.raises(ValueError, match=r"expected a 1-D or 2-D array"):
        cvarl.identify(None, rng.standard_normal((10, 2, 2)))
    with pytest.raises(ValueError, match=r"episodes: expected shape \(100,\)"):
        cvarl.identify(None, rng.standard_normal(100), episodes=np.zeros(99))
    with pytest.raises(ValueError, match=r"episode 1: 1 inputs and 2 outputs, expected 1 and 1"):
        cvarl.identify([rng.standard_normal(50)] * 2,
                       [rng.standard_normal(50), rng.standard_normal((50, 2))])
    model = cvarl.identify(rng.standard_normal(300), rng.standard_normal(300), max_lag=2)
    with pytest.raises(ValueError, match="u: 2 columns, the model has 1 inputs"):
        model.simulate(np.zeros((10, 2)))


def test_bad_model_file_names_the_key(tmp_path):
    path = tmp_path / "m.json"
    path.write_text('{"l": 1}')
    with pytest.raises(ValueError, match=str(path)):
        cvarl.load_model(path)
