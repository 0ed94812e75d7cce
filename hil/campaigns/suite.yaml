# The scenario suite (hil/scenarios/suite/): the paper path at 0.5, 1, 2 and 3 m/s, headland
# turns of 5, 8 and 12 m, an S-bend, a 10 deg cross slope, a soil patch on a curve and the paper
# path at 3 m/s with a loaded trailer, each on the kinematic and the dynamic plant and with each
# controller set (66 runs, lockstep). Every combination runs the same seed (common_seeds), so the
# controller sets and plants differ only in themselves, not in their RTK noise. campaign.md's "Tracking per combination" table holds the
# mean / max error per body on the straights and the curves (docs/results.md).
#   hitch campaign run --spec hil/campaigns/suite.yaml --out out/campaign/suite
name: suite
seed: 1
keep_logs: none
grid:
  common_seeds: true
  axes:
    base: [../scenarios/suite/paper-0.5.yaml, ../scenarios/suite/paper-1.yaml, ../scenarios/suite/paper-2.yaml,
           ../scenarios/suite/paper-3.yaml, ../scenarios/suite/headland-5.yaml, ../scenarios/suite/headland-8.yaml,
           ../scenarios/suite/headland-12.yaml, ../scenarios/suite/s-bend.yaml, ../scenarios/suite/cross-slope-10.yaml,
           ../scenarios/suite/soil-patch-curve.yaml, ../scenarios/suite/paper-3-loaded.yaml]
    scenario.plant.model: [kinematic, dynamic]
    scenario.controller: [cooperative, decentralized, centralized]
