# The best recipe per task (docs/results.md "Where each task stands"), as one resumable suite: SimLauncher, IBRL and
# RLPD on all three tasks, pick_place's three ablations, Takeaway 2 (RLPD with 100 or 20 twin demos, and its
# control with 20 scripted-expert demos in `real`), Takeaway 3 (SimLauncher with a hybrid D_sim) and pick_place's
# recipe with the gripper CQL penalty, and IBRL with that penalty on pick_place and pick_insert, 3 seeds each,
# 15 000 env steps, evaluation trials every 1000 steps, `real` profile. Every run's TrainConfig is the one the probe
# scripts gave the run of the same method and seed in the results tables (docs/results/probes/place_round22.sh,
# takeaway2_round34.sh, takeaway3_round35.sh, place_round37.sh, baselines_round38.sh, dex_round17.sh / dex_round23.sh, insert_round20.sh); inputs the method
# does not read (RLPD's D_sim, IBRL's D_sim) are left out, which changes nothing (simlauncher/rl/train_loop.py loads
# only the buffers in the method's mix).
#
# Inputs: the `prepare:` list below holds the commands that build every artifact under `tasks:` (each resumes;
# the wall times are this 2-core machine's, docs/results.md). `simlauncher experiment` runs the ones whose artifacts
# are missing, in order, before the first run (`--dry-run` lists them; `--no-prepare` only checks), so on a fresh
# clone the one command
#   simlauncher experiment configs/experiments/best_recipes.yaml [--only pick_place]   # 60 runs, 2 at a time
# builds the inputs of the selected runs' tasks and then trains.
# The BC-alone rows come from `simlauncher pretrain eval` (the same scripts' evalbc stages), not from this suite.
name: best_recipes
description: The best recipe per task, 3 seeds, 15 000 env steps; SimLauncher / IBRL / RLPD, pick_place's ablations and Takeaways 2 and 3.
out_dir: runs/experiments/best_recipes
results_dir: docs/results/best_recipes_suite
workers: 2
reset_s: 10.0
control_hz: 10.0
train:
  profile: real
  steps: 15000          # issue 9's budget: 25 robot-minutes at 10 Hz
  image_size: 64
  utd: 1
  batch_size: 256
  warmup_steps: 500
  checkpoint_every: 500
  eval_every: 1000
  eval_trials: 20
tasks:
  pick_place:           # fourteenth round's launch: the seed-1 BC (1500 steps), chosen by its D_real yield
    sim_bc: runs/bcvar/s1/bc_policy.rec
    human_bc: runs/exp/pick_place_sel/bc_human_s1.rec
    sim_demos: runs/exp/pick_place/dsim
    real_demos: runs/exp/pick_place_sel/sel_s1
    human_demos: runs/exp/pick_place/human0
    sim_demos_20: runs/exp/pick_place/dsim/ep_0000[01][0-9]   # Takeaway 2: D_sim's first 20 (episode ids 0-19)
    expert_real_demos: runs/exp/pick_place/expert_real0       # Takeaway 2's control: 20 scripted-expert demos in `real`
    sim_demos_hybrid: runs/exp/pick_place/dsim_hybrid         # Takeaway 3: 100 training episodes of the SAC state policy
    sim_demos_hybrid_ppo: runs/exp/pick_place/dsim_hybrid_ppo # ... and of a PPO one, all 100 failures (thirty-sixth round)
  pick_insert:          # nineteenth / twentieth rounds: BC on latency-1 twin demos at 128², selection candidate 0
    sim_bc: runs/exp/pick_insert/bc_slotlat128_s0/bc_policy.rec
    human_bc: runs/exp/pick_insert_sel19/bc_human.rec
    sim_demos: runs/exp/pick_insert/dslot_lat1_128
    real_demos: runs/exp/pick_insert_sel19/sel_0
    human_demos: runs/exp/pick_insert/human0_funnel128
  dex_grasp:            # sixteenth round: selection candidate 1 (BC seed 0 at 3000 steps)
    sim_bc: runs/exp/dex_grasp/bc_sim_s0/bc_policy.rec
    human_bc: runs/exp/dex_grasp_sel/bc_human.rec
    sim_demos: runs/exp/dex_grasp/dsim
    real_demos: runs/exp/dex_grasp_sel/sel_1
    human_demos: runs/exp/dex_grasp/human0
prepare:   # in order; a step is skipped when every artifact it provides exists (simlauncher/experiments/prepare.py)
  - task: pick_place    # D_sim, the 20 stand-in human demos, the launch BC, its D_real, IBRL's head: about 15 min
    provides: [sim_demos, human_demos, sim_bc, real_demos, human_bc]
    run: docs/results/probes/place_round22.sh inputs bc dreal headbc
  - task: pick_place    # Takeaway 2's control: 20 scripted-expert demos in `real`, about 2 min
    provides: [expert_real_demos]
    run: docs/results/probes/takeaway2_round34.sh expreal
  - task: pick_place    # Takeaway 3: the SAC and PPO state policies' training episodes as D_sim, about 75 min
    provides: [sim_demos_hybrid, sim_demos_hybrid_ppo]
    run: docs/results/probes/takeaway3_round35.sh hybrid hybrid_ppo
  - task: dex_grasp     # the state policy, D_sim, the human demos and 4 BC seeds (the row's inputs need AVX-512
                        # convolution kernels: DNNL_MAX_CPU_ISA=AVX512_CORE on such a host; AVX2 gives the rebuilt ones)
    provides: [sim_demos, human_demos, sim_bc]
    run: docs/results/probes/dex_inputs.sh state demos bc_0 bc_1 bc_2 bc_3
  - task: dex_grasp     # the launch selection over those BCs, the chosen one's D_real, IBRL's head
    provides: [real_demos, human_bc]
    run: NO_RL=1 docs/results/probes/dex_round16.sh
  - task: pick_insert   # the latency-1 twin demos and 2 BC seeds
    provides: [sim_demos, sim_bc]
    run: docs/results/probes/insert_round19.sh dlat bclat_0 bclat_1
  - task: pick_insert   # the 20 stand-in human demos
    provides: [human_demos]
    run: docs/results/probes/insert_inputs.sh human
  - task: pick_insert   # the launch selection, D_real, IBRL's head
    provides: [real_demos, human_bc]
    run: docs/results/probes/insert_round20.sh launch
groups:
  - name: pick_place
    tasks: [pick_place]
    methods: [simlauncher, ibrl, rlpd]
    seeds: [0, 1, 2]
    train: {agent_overrides: {gripper_epsilon: 0.1, proposal_margin: 0.02}}   # fourteenth round
    per_method:
      rlpd: {agent_overrides: {gripper_epsilon: 0.1}}      # no proposal, so no margin
  - name: pick_place_ablations   # twenty-third / twenty-fourth rounds: SimLauncher's settings and inputs
    tasks: [pick_place]
    methods: [no_sim_demo, no_real_demo, no_action_proposal]
    seeds: [0, 1, 2]
    train: {agent_overrides: {gripper_epsilon: 0.1, proposal_margin: 0.02}}
  - name: pick_place_takeaway2   # thirty-fourth round: RLPD with twin demos in place of the 20 human demos
    tasks: [pick_place]
    methods: [rlpd]
    variant: sim100
    inputs: {real_demos: sim_demos}
    seeds: [0, 1, 2]
    train: {agent_overrides: {gripper_epsilon: 0.1}}
  - name: pick_place_takeaway2
    tasks: [pick_place]
    methods: [rlpd]
    variant: sim20
    inputs: {real_demos: sim_demos_20}
    seeds: [0, 1, 2]
    train: {agent_overrides: {gripper_epsilon: 0.1}}
  - name: pick_place_takeaway2   # its control: the scripted expert's demos recorded in `real` (takeaway2_round34.sh expreal)
    tasks: [pick_place]
    methods: [rlpd]
    variant: expreal
    inputs: {real_demos: expert_real_demos}
    seeds: [0, 1, 2]
    train: {agent_overrides: {gripper_epsilon: 0.1}}
  - name: pick_place_takeaway3   # thirty-fifth round: SimLauncher's recipe with a hybrid D_sim (failures included)
    tasks: [pick_place]
    methods: [simlauncher]
    variant: hybrid
    inputs: {sim_demos: sim_demos_hybrid}
    seeds: [0, 1, 2]
    train: {agent_overrides: {gripper_epsilon: 0.1, proposal_margin: 0.02}}
  - name: pick_place_takeaway3_ppo   # thirty-sixth round: the same with a failure-only D_sim (PPO's training episodes)
    tasks: [pick_place]
    methods: [simlauncher]
    variant: hybrid-ppo
    inputs: {sim_demos: sim_demos_hybrid_ppo}
    seeds: [0, 1, 2]
    train: {agent_overrides: {gripper_epsilon: 0.1, proposal_margin: 0.02}}
  - name: pick_place_gripper_penalty   # thirty-seventh round: the recipe with pick_insert's gripper CQL penalty
    tasks: [pick_place]
    methods: [simlauncher]
    variant: gcql05
    seeds: [0, 1, 2]
    train: {agent_overrides: {gripper_epsilon: 0.1, proposal_margin: 0.02, gripper_cql_weight: 0.5}}
  - name: pick_place_ibrl_gripper_penalty   # thirty-eighth round: IBRL with the same penalty (baselines_round38.sh)
    tasks: [pick_place]
    methods: [ibrl]
    variant: gcql05
    seeds: [0, 1, 2]
    train: {agent_overrides: {gripper_epsilon: 0.1, proposal_margin: 0.02, gripper_cql_weight: 0.5}}
  - name: pick_insert
    tasks: [pick_insert]
    methods: [simlauncher, ibrl, rlpd]
    seeds: [0, 1, 2]
    train: {image_size: 128, agent_overrides: {gripper_epsilon: 0.1, proposal_margin: 0.02}}
    per_method:
      simlauncher: {agent_overrides: {gripper_epsilon: 0.1, proposal_margin: 0.02, gripper_cql_weight: 0.5}}  # twentieth round
      rlpd: {agent_overrides: {gripper_epsilon: 0.1}}
  - name: pick_insert_ibrl_gripper_penalty   # thirty-eighth round: IBRL with SimLauncher's gripper penalty
    tasks: [pick_insert]
    methods: [ibrl]
    variant: gcql05
    seeds: [0, 1, 2]
    train: {image_size: 128, agent_overrides: {gripper_epsilon: 0.1, proposal_margin: 0.02, gripper_cql_weight: 0.5}}
  - name: dex_grasp
    tasks: [dex_grasp]
    methods: [simlauncher, ibrl, rlpd]
    seeds: [0, 1, 2]
    train: {agent_overrides: {}}
    per_method:
      simlauncher: {agent_overrides: {actor_residual_scale: 0.05, actor_update_after: 1000}}   # seventeenth round
      ibrl: {agent_overrides: {proposal_margin: 0.02}}                                       # sixteenth round
