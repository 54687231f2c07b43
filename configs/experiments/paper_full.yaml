# The full protocol of paper §IV on the simulated robot (the `real` profile plays the physical world).
# One command:  simlauncher experiment configs/experiments/paper_full.yaml
# Resumable run by run; 2 spawn workers by default (raise `workers` on a bigger machine).
# Inputs per task, under runs/exp/<task>/, are built by the `prepare:` commands below where missing (the
# same command runs them before the first run; `--prepare-only` builds and stops). Budget: 3 tasks x 4 methods x 3 seeds x 15 000 steps + ablations + takeaways
# = 72 runs; at ~25-30 min of one core per 15 000-step run that is ~15 CPU-core-hours.
name: paper_full
description: SimLauncher vs IBRL / RLPD (20 human demos) vs BC; ablations; Takeaways 2 and 3.
out_dir: runs/experiments/paper_full
results_dir: docs/results/paper_full
workers: 2
reset_s: 10.0          # assumed robot reset time per episode for the wall-clock axis (not measured)
control_hz: 10.0       # paper §IV: 10 Hz control
train:
  profile: real
  steps: 15000         # the issue's goal: >= 95 % within 15 000 env steps
  image_size: 64       # rendered size = the encoder's 64² input (D_sim was rendered at 64² too)
  utd: 1
  batch_size: 256
  warmup_steps: 500
  checkpoint_every: 2000
tasks:
  pick_place:
    sim_bc: runs/exp/pick_place/bc_sim/bc_policy.rec        # pretrain bc on D_sim (trains the encoder)
    human_bc: runs/exp/pick_place/bc_human.rec              # experiment head-bc: same frozen encoder
    sim_demos: runs/exp/pick_place/dsim                     # success-only sim demos (100+)
    real_demos: runs/exp/pick_place/dreal                   # 20 successful sim-BC rollouts in `real`
    human_demos: runs/exp/pick_place/human0                  # 20 stand-in human demos in `real`
    sim_demos_20: ["runs/exp/pick_place/dsim/ep_00000[0-9]*", "runs/exp/pick_place/dsim/ep_00001[0-9]*"]
    sim_demos_hybrid: runs/exp/pick_place/dsim_hybrid        # pretrain render <state run>/hybrid
  pick_insert:
    sim_bc: runs/exp/pick_insert/bc_sim/bc_policy.rec
    human_bc: runs/exp/pick_insert/bc_human.rec
    sim_demos: runs/exp/pick_insert/dsim
    real_demos: runs/exp/pick_insert/dreal
    human_demos: runs/exp/pick_insert/human0
  dex_grasp:
    sim_bc: runs/exp/dex_grasp/bc_sim/bc_policy.rec
    human_bc: runs/exp/dex_grasp/bc_human.rec
    sim_demos: runs/exp/dex_grasp/dsim
    real_demos: runs/exp/dex_grasp/dreal
    human_demos: runs/exp/dex_grasp/human0
prepare:   # in order; a step is skipped when every artifact it provides exists (simlauncher/experiments/prepare.py)
  - task: pick_place      # D_sim from the scripted expert, the BC, 20 stand-in human demos, IBRL's head, D_real
    provides: [sim_demos, sim_demos_20, sim_bc, human_demos, human_bc, real_demos]
    run: scripts/prep_task_inputs.sh pick_place expert
  - task: pick_place      # Takeaway 3: 100 training episodes of a SAC state policy as D_sim
    provides: [sim_demos_hybrid]
    run: docs/results/probes/takeaway3_round35.sh hybrid
  - task: pick_insert
    provides: [sim_demos, sim_bc, human_demos, human_bc, real_demos]
    run: scripts/prep_task_inputs.sh pick_insert expert
  - task: dex_grasp       # D_sim from the SAC state policy (no scripted expert grasps with the hand)
    provides: [sim_demos, sim_bc, human_demos, human_bc, real_demos]
    run: docs/results/probes/dex_inputs.sh state && scripts/prep_task_inputs.sh dex_grasp runs/pre2/s19_dex_seed1_bc10
groups:
  - name: main                     # Fig. 3 + Table I
    methods: [simlauncher, ibrl, rlpd, bc]
    seeds: [0, 1, 2]
  - name: ablations                # Fig. 5: w/o sim demos, w/o real demos, w/o action proposal
    tasks: [pick_place]
    methods: [no_sim_demo, no_real_demo, no_action_proposal]
    seeds: [0, 1, 2]
  - name: takeaway2                # RLPD with 100 sim demos (vs main's 20 human demos)
    tasks: [pick_place]
    methods: [rlpd]
    variant: sim100
    inputs: {real_demos: sim_demos}
    seeds: [0, 1, 2]
  - name: takeaway2                # RLPD with 20 sim demos
    tasks: [pick_place]
    methods: [rlpd]
    variant: sim20
    inputs: {real_demos: sim_demos_20}
    seeds: [0, 1, 2]
  - name: takeaway3                # SimLauncher with hybrid sim demos (vs main's success-only)
    tasks: [pick_place]
    methods: [simlauncher]
    variant: hybrid
    inputs: {sim_demos: sim_demos_hybrid}
    seeds: [0, 1, 2]
