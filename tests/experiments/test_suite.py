"""Suite YAML → runs: method roles, re-pointed inputs, and clear errors for bad suites."""
import pytest

from simlauncher.experiments.suite import SuiteError, load_suite, parse_suite

ART = {"sim_bc": "b/sim.rec", "human_bc": "b/human.rec", "sim_demos": "d/sim", "real_demos": "d/real",
       "human_demos": ["d/human/ep_0*", "d/human/ep_1*"], "sim_demos_20": "d/sim/ep_0000[01]*"}


def _suite(**over):
    data = {"name": "t", "out_dir": "runs/x", "train": {"steps": 100, "image_size": 64},
            "tasks": {"pick_place": ART},
            "groups": [{"name": "main", "methods": ["simlauncher", "ibrl", "rlpd", "bc"], "seeds": [0, 1]},
                       {"name": "takeaway2", "methods": ["rlpd"], "variant": "sim20", "inputs": {"real_demos": "sim_demos_20"}}]}
    data.update(over)
    return data


def test_runs_get_their_method_inputs():
    s = parse_suite(_suite())
    assert len(s.runs) == 9 and s.workers == 2
    by = {r.run_id: r for r in s.runs}
    sl = by["main/pick_place/simlauncher/seed1"].config
    assert (sl.bc, sl.sim_demos, sl.real_demos, sl.seed, sl.steps, sl.image_size) == ("b/sim.rec", ("d/sim",), ("d/real",), 1, 100, 64)
    ib = by["main/pick_place/ibrl/seed0"].config
    assert ib.bc == "b/human.rec" and ib.real_demos == ("d/human/ep_0*", "d/human/ep_1*") and ib.sim_demos == ()
    rl = by["main/pick_place/rlpd/seed0"].config
    assert rl.bc is None and rl.encoder == "b/sim.rec"  # one frozen sim encoder for every method
    t2 = by["takeaway2/pick_place/rlpd-sim20/seed0"]
    assert t2.label == "rlpd:sim20" and t2.config.real_demos == ("d/sim/ep_0000[01]*",)
    assert t2.config.out_dir == "runs/x/takeaway2/pick_place/rlpd-sim20/seed0"


def test_per_method_settings_apply_to_that_method_only():
    group = {"name": "g", "methods": ["simlauncher", "ibrl", "rlpd"],
             "train": {"agent_overrides": {"proposal_margin": 0.02}},
             "per_method": {"simlauncher": {"agent_overrides": {"proposal_margin": 0.02, "gripper_cql_weight": 0.5}},
                            "rlpd": {"agent_overrides": {}, "utd": 2}}}
    by = {r.method: r.config for r in parse_suite(_suite(groups=[group])).runs}
    assert by["simlauncher"].agent_overrides == {"proposal_margin": 0.02, "gripper_cql_weight": 0.5}
    assert by["ibrl"].agent_overrides == {"proposal_margin": 0.02} and by["ibrl"].utd == 1
    assert by["rlpd"].agent_overrides == {} and by["rlpd"].utd == 2
    assert all(c.steps == 100 for c in by.values())  # the suite's train still applies under both levels


@pytest.mark.parametrize("over, match", [
    ({"groups": [{"name": "g", "methods": ["ibrl"], "per_method": {"rlpd": {"utd": 2}}}]},
     r"per_method: \['rlpd'\] not in this group's methods"),
    ({"groups": [{"name": "g", "methods": ["ibrl"], "per_method": {"ibrl": {"seed": 2}}}]},
     r"groups\[0\].per_method.ibrl: unknown or suite-managed"),
    ({"groups": [{"name": "g", "methods": ["sac"]}]}, "unknown method 'sac'"),
    ({"groups": [{"name": "g", "methods": ["ibrl"], "inputs": {"real_demos": "nope"}}]}, "artifact 'nope'"),
    ({"tasks": {"pick_place": {"sim_bc": "x"}}}, "needs artifact 'sim_demos'"),
    ({"train": {"stepz": 3}}, r"unknown or suite-managed TrainConfig fields \['stepz'\]"),
    ({"train": {"seed": 3}}, "suite-managed"),
    ({"train": {"agent_overrides": {"proposal_margn": 0.02}}}, r"train.agent_overrides: \['proposal_margn'\] are not"),
    ({"tasks": {"pick_and_place": ART}}, "unknown task 'pick_and_place'"),
    ({"groups": []}, "no `groups:`"),
    ({"groups": [{"name": "g", "methods": ["bc"]}, {"name": "g", "methods": ["bc"]}]}, "appear twice"),
    ({"colour": 1}, "unknown top-level keys"),
])
def test_bad_suites_say_what_is_wrong(over, match):
    with pytest.raises(SuiteError, match=match):
        parse_suite(_suite(**over))


def test_committed_suites_parse():
    full = load_suite("configs/experiments/paper_full.yaml")
    reduced = load_suite("configs/experiments/reduced_cpu.yaml")
    methods = {r.label for r in full.runs}
    assert {"simlauncher", "ibrl", "rlpd", "bc", "no_sim_demo", "no_real_demo", "no_action_proposal"} <= methods
    assert {r.task for r in full.runs} == {"pick_place", "pick_insert", "dex_grasp"}
    assert all(r.config.steps == 15_000 for r in full.runs if r.group == "main")
    assert len({r.seed for r in full.runs}) == 3 and reduced.runs


def test_best_recipes_suite_gives_each_method_its_recipe():
    runs = {r.run_id: r.config for r in load_suite("configs/experiments/best_recipes.yaml").runs}
    assert len(runs) == 60 and all(c.steps == 15_000 and c.eval_every == 1000 for c in runs.values())
    ins = {m: runs[f"pick_insert/pick_insert/{m}/seed1"] for m in ("simlauncher", "ibrl", "rlpd")}
    assert ins["simlauncher"].agent_overrides["gripper_cql_weight"] == 0.5 and ins["simlauncher"].image_size == 128
    assert "gripper_cql_weight" not in ins["ibrl"].agent_overrides  # IBRL ran with the margin only
    assert ins["rlpd"].agent_overrides == {"gripper_epsilon": 0.1} and ins["rlpd"].bc is None
    sim20 = runs["pick_place_takeaway2/pick_place/rlpd-sim20/seed2"]  # Takeaway 2: twin demos in the human demos' place
    assert sim20.real_demos == ("runs/exp/pick_place/dsim/ep_0000[01][0-9]",) and sim20.sim_demos == ()
    assert runs["pick_place_takeaway2/pick_place/rlpd-expreal/seed0"].real_demos == ("runs/exp/pick_place/expert_real0",)
    hybrid = runs["pick_place_takeaway3/pick_place/simlauncher-hybrid/seed1"]  # Takeaway 3: only D_sim changes
    assert hybrid.sim_demos == ("runs/exp/pick_place/dsim_hybrid",)
    assert hybrid.agent_overrides == runs["pick_place/pick_place/simlauncher/seed1"].agent_overrides
    assert hybrid.real_demos == runs["pick_place/pick_place/simlauncher/seed1"].real_demos
    failures = runs["pick_place_takeaway3_ppo/pick_place/simlauncher-hybrid-ppo/seed2"]  # ... with PPO's failures
    assert failures.sim_demos == ("runs/exp/pick_place/dsim_hybrid_ppo",)
    assert failures.agent_overrides == hybrid.agent_overrides and failures.bc == hybrid.bc
    penalty = runs["pick_place_gripper_penalty/pick_place/simlauncher-gcql05/seed0"]  # the recipe + the penalty
    assert penalty.agent_overrides == {**hybrid.agent_overrides, "gripper_cql_weight": 0.5}
    assert (penalty.sim_demos, penalty.real_demos, penalty.bc) == (
        runs["pick_place/pick_place/simlauncher/seed0"].sim_demos, hybrid.real_demos, hybrid.bc)
    for task in ("pick_place", "pick_insert"):  # IBRL with the penalty: IBRL's inputs, SimLauncher's penalty
        fair = runs[f"{task}_ibrl_gripper_penalty/{task}/ibrl-gcql05/seed1"]
        plain = runs[f"{task}/{task}/ibrl/seed1"]
        assert fair.agent_overrides == {**plain.agent_overrides, "gripper_cql_weight": 0.5}
        assert (fair.bc, fair.real_demos, fair.image_size) == (plain.bc, plain.real_demos, plain.image_size)
    dex = runs["dex_grasp/dex_grasp/simlauncher/seed2"]
    assert dex.agent_overrides == {"actor_residual_scale": 0.05, "actor_update_after": 1000} and dex.image_size == 64


def test_missing_file_and_bad_yaml(tmp_path):
    with pytest.raises(SuiteError, match="does not exist"):
        load_suite(tmp_path / "nope.yaml")
    (tmp_path / "bad.yaml").write_text("name: [unclosed\n")
    with pytest.raises(SuiteError, match="not valid YAML"):
        load_suite(tmp_path / "bad.yaml")
