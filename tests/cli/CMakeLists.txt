# Command-line behaviour, as a user meets it: values, exit codes and messages.
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect.sh)
set(DATA ${CMAKE_CURRENT_SOURCE_DIR}/../data)

function(caligo_cli_test name code regex)
  add_test(NAME cli.${name} COMMAND ${EXPECT} ${code} "${regex}" -- $<TARGET_FILE:caligo> ${ARGN})
endfunction()

# Published values.
caligo_cli_test(threshold_faa_paper 0 "threshold_luminance_cd_m2 +12\\.54"
  rvr threshold --model faa --background 8cd/m2 --size-arcmin 5)
caligo_cli_test(threshold_icao_paper 0 "\"threshold_luminance_cd_m2\": 8\\.47"
  rvr threshold --model icao --background 8cd/m2 --size-arcmin 5 --json)
caligo_cli_test(threshold_fl_input 0 "background_cd_m2 +6\\.85"
  rvr threshold --model faa --background 2fL)
caligo_cli_test(threshold_custom 0 "threshold_lx +3\\.16"
  rvr threshold --model custom --calibration ${DATA}/threshold_pilot_tuned.toml --background 10cd/m2)
caligo_cli_test(threshold_blackwell 0 "model +blackwell"
  rvr threshold --model blackwell --field-factor 3 --background 1cd/m2 --size-arcmin 3.6)
caligo_cli_test(forward_allard_1208 0 "\"allard_m\": 1208\\.92"
  rvr forward --mor 400m --background 1e-3cd/m2 --light 10000cd --threshold icao --json)
caligo_cli_test(forward_metar 0 "\"metar\": \"R28L/3500FT\""
  rvr forward --mor 400m --background 1e-3cd/m2 --light 10000cd --threshold icao --runway 28L --json)
caligo_cli_test(forward_metar_icao 0 "metar +R08/1200"
  rvr forward --sigma 0.0075/m --background 1e-3cd/m2 --light 10kcd --threshold icao --rules icao --runway 08)
caligo_cli_test(inverse_sigma_allard 0 "\"sigma_allard_per_m\": 0\\.021639"
  rvr inverse --rvr 500m --background 1e-3cd/m2 --light 10000cd --threshold icao --json)
caligo_cli_test(inverse_feet 0 "governing +allard"
  rvr inverse --rvr 1800ft --background 0.001cd/m2 --light 10000cd --threshold faa)
caligo_cli_test(table 0 "CAT IIIb +150"
  rvr table)
caligo_cli_test(table_json 0 "\"rows\""
  rvr table --threshold faa --light 5000cd --step 4 --json)
caligo_cli_test(help 0 "Subcommands:" --help)
caligo_cli_test(rvr_forward_help 0 "--koschmieder-cutoff" rvr forward --help)
caligo_cli_test(version 0 "caligo 0\\.1\\.0" --version)

# Bad usage and bad input: a message naming the option, exit code 2.
caligo_cli_test(no_subcommand 2 "subcommand")
caligo_cli_test(no_unit 2 "--background: '8' has no unit: give a luminance in cd/m2, nt or fL"
  rvr threshold --model faa --background 8)
caligo_cli_test(unknown_unit 2 "--light: unknown unit 'W'"
  rvr inverse --rvr 500m --background 1cd/m2 --light 100W --threshold icao)
caligo_cli_test(zero_range 2 "--rvr: '0m': a length must be greater than zero"
  rvr inverse --rvr 0m --background 1cd/m2 --light 100cd --threshold icao)
caligo_cli_test(negative_range 2 "--mor: .*greater than zero"
  rvr forward --mor -400m --background 1cd/m2 --light 100cd --threshold icao)
caligo_cli_test(nan_background 2 "--background: 'nan cd/m2' is not a finite number"
  rvr threshold --model icao --background "nan cd/m2")
caligo_cli_test(inf_light 2 "--light: 'infcd' is not a finite number"
  rvr inverse --rvr 500m --background 1cd/m2 --light infcd --threshold icao)
caligo_cli_test(missing_background 2 "--background is required"
  rvr threshold --model faa)
caligo_cli_test(missing_value 2 "--background"
  rvr threshold --model faa --background)
caligo_cli_test(unknown_model 2 "--model"
  rvr threshold --model nasa --background 1cd/m2)
caligo_cli_test(custom_without_file 2 "--calibration: the custom threshold model needs"
  rvr threshold --model custom --background 1cd/m2)
caligo_cli_test(custom_missing_file 2 "--calibration: /nonexistent.toml: cannot open"
  rvr threshold --model custom --calibration /nonexistent.toml --background 1cd/m2)
caligo_cli_test(bad_size 2 "--size-arcmin: 'five' is not a number"
  rvr threshold --model faa --background 1cd/m2 --size-arcmin five)
caligo_cli_test(sigma_and_mor 2 "excludes"
  rvr forward --sigma 0.01/m --mor 300m --background 1cd/m2 --light 100cd --threshold icao)
caligo_cli_test(neither_sigma_nor_mor 2 "exactly one of --sigma"
  rvr forward --background 1cd/m2 --light 100cd --threshold icao)
caligo_cli_test(bad_runway 2 "--runway"
  rvr forward --mor 300m --background 1cd/m2 --light 100cd --threshold icao --runway 40)
caligo_cli_test(bad_step 2 "--step"
  rvr table --step 6)
caligo_cli_test(unreachable_with_cutoff 2 "--rvr: with the Koschmieder cut-off"
  rvr inverse --rvr 2000m --background 1cd/m2 --light 20cd --threshold faa --koschmieder-cutoff)
