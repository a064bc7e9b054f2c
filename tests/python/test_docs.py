"""The worked examples of docs/python.md, run as written."""
import os
import re

import cvarl
from gif_format import gif_blocks

DOC = os.path.join(cvarl.SOURCE_DIR, "docs", "python.md")


def examples():
    with open(DOC) as f:
        return re.findall(r"```python\n(.*?)```", f.read(), flags=re.S)


def run_example(code, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    exec(compile(code, DOC, "exec"), {})


def test_three_examples():
    assert len(examples()) == 3


def test_identify_a_daisy_record(tmp_path, monkeypatch, capsys):
    run_example(examples()[0], tmp_path, monkeypatch)
    assert (tmp_path / "dryer.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    model = cvarl.load_model(tmp_path / "dryer.json")
    assert model.n >= 2 and model.output_names == ["y_air_temp"]


def test_random_policy_frames(tmp_path, monkeypatch, capsys):
    run_example(examples()[1], tmp_path, monkeypatch)
    out = capsys.readouterr().out
    steps = int(out.split(" steps;")[0].split()[-1])
    width, height, images = gif_blocks((tmp_path / "random.gif").read_bytes())
    assert images == (steps + 4) // 5  # every 5th frame
    env = cvarl.env.SoccerEnv(render_mode="rgb_array")
    env.reset(seed=1)
    assert (height, width, 3) == env.render().shape


def test_replay_a_runs_agents(tmp_path, monkeypatch, tiny_run, capsys):
    monkeypatch.setenv("CVARL_RUN", str(tiny_run))
    run_example(examples()[2], tmp_path, monkeypatch)
    assert "'trials': 20" in capsys.readouterr().out
