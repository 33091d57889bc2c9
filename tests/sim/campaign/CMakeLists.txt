# tests/sim/campaign — the campaign core (issue 12): the run monitors on constructed traces that
# break each one, the plan (seeds, fault draws, shards, the campaign: block), the lines, the
# summary and the append-only run log. No simulator; a few seconds together.
mer_add_gtest(sim_campaign_monitors_test LABELS campaign unit SOURCES monitors_test.cpp LIBS mer_sim_monitors)
mer_add_gtest(sim_campaign_plan_test LABELS campaign unit SOURCES plan_test.cpp LIBS mer_sim_campaign)
mer_add_gtest(sim_campaign_results_test LABELS campaign unit SOURCES results_test.cpp
  LIBS mer_sim_campaign nlohmann_json::nlohmann_json)
# The monitors' world-facing rules on real runs (keep-out footprint vs FCL, NORTH; ~2 s).
mer_add_gtest(sim_campaign_monitors_sim_test LABELS campaign sim SOURCES monitors_sim_test.cpp
  LIBS mer_sim_monitors mer_sim_runner)
target_compile_definitions(sim_campaign_monitors_sim_test PRIVATE MER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
