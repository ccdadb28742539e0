# The config stage turns TOML files and built-in defaults into the Options of every stage.
ermcsi_stage(config
  SOURCES
    toml_reader.cpp
    design_config.cpp
    tuning_config.cpp
    scenario_config.cpp
    campaign_toml.cpp
    campaign_config.cpp
    controller_keys.cpp
    design_file.cpp
    tuned_controller_file.cpp
  DEPS ermcsi_report tomlplusplus::tomlplusplus)
