# Command-line behaviour, as a user meets it: values, exit codes and messages.
set(EXPECT ${CMAKE_CURRENT_SOURCE_DIR}/expect.sh)
set(DATA ${CMAKE_CURRENT_SOURCE_DIR}/../data)

function(caligo_cli_test name code regex)
  add_test(NAME cli.${name} COMMAND ${EXPECT} ${code} "${regex}" -- $<TARGET_FILE:caligo> ${ARGN})
endfunction()

# Published values.
caligo_cli_test(threshold_faa_paper 0 "threshold_luminance_cd_m2 +12\\.54"
  rvr threshold --model faa --background 8cd/m2 --size-arcmin 5)
# The paper's worked example reads the ICAO day curve at 8 cd/m2: its 2 fL switch. Continuous
# (the default), 8 cd/m2 is under the curve's meeting with the night limit: 8 + 8e-7 / omega.
caligo_cli_test(threshold_icao_paper 0 "\"threshold_luminance_cd_m2\": 8\\.47"
  rvr threshold --model icao --background 8cd/m2 --size-arcmin 5 --night-switch 2fL --json)
caligo_cli_test(threshold_icao_continuous 0 "\"threshold_luminance_cd_m2\": 8\\.4815"
  rvr threshold --model icao --background 8cd/m2 --size-arcmin 5 --json)
caligo_cli_test(threshold_bad_night_switch 2 "--night-switch: "
  rvr threshold --model icao --background 8cd/m2 --night-switch dusk)
caligo_cli_test(threshold_fl_input 0 "background_cd_m2 +6\\.85"
  rvr threshold --model faa --background 2fL)
caligo_cli_test(threshold_custom 0 "threshold_lx +3\\.16"
  rvr threshold --model custom --calibration ${DATA}/threshold_pilot_tuned.toml --background 10cd/m2)
# Crumey (2014, MNRAS 442:2600) eq. for a 3.6' disc at B = 1 cd/m2, F = 3, evaluated apart:
# R(1) = 6.128e-8 sr, C_inf = 4.2746e-3, q = 0.8861 -> 2.00813e-7 lx, +B: 1.23315 cd/m2.
caligo_cli_test(threshold_blackwell 0 "model +blackwell\n.*\nthreshold_lx +2\\.0081[23][0-9]*e-07\n.*\n.*\nthreshold_luminance_cd_m2 +1\\.2331[0-9]*"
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
# Allard's law solved apart: CAT II at night, I = 10000 cd, E_t = 8e-7 lx (ICAO night limit),
# R = 1200 ft = 365.76 m: sigma = ln(I / (E_t R^2)) / R = 0.0312911 /m; CAT IIIb's 150 ft row.
caligo_cli_test(table 0 "CAT II +1200 +365\\.8 +night +0\\.001 +0\\.031291[0-9]* .*CAT IIIb +150"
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

# caligo sky: the NREL SPA reference point, series, and bad input.
set(SPA --lat 39.742476 --lon -105.1786 --time 2003-10-17T12:30:30-07:00 --elevation 1830.14m
        --pressure 820hPa --temperature 11C --delta-t 67)
caligo_cli_test(sky_spa 0 "\"azimuth_deg\": 194\\.33[0-9]+,\n +\"elevation_deg\": 39\\.88"
  sky ${SPA} --json)
# At the sun's -4.434 deg: the Explanatory Supplement's -5..-0.8 deg band gives 19.12 lx, an
# overcast sky (USNO divisor 3) 6.374 lx; the horizon 3E / (7 pi) = 0.8695 cd/m2.
caligo_cli_test(sky_text 0 "sun\\.elevation_deg +-4\\.434[0-9]*\n.*\n.*\nsun\\.illuminance_lx +6\\.37[0-9]*\n(.*\n)*background_luminance_cd_m2 +0\\.869[0-9]*"
  sky --lat 47.45 --lon 8.56 --time 2026-12-13T16:00Z --sky overcast)
# The same sky as a CIE uniform sky: B = E / pi = 6.37406 / pi = 2.0289 cd/m2; a site's ratio
# 0.1 cd/m2 per lx: 0.6374 cd/m2.
caligo_cli_test(sky_background_uniform 0 "background_luminance_cd_m2 +2\\.0289[0-9]*\nbackground_model +uniform"
  sky --lat 47.45 --lon 8.56 --time 2026-12-13T16:00Z --sky overcast --background-model uniform)
caligo_cli_test(sky_background_ratio 0 "background_luminance_cd_m2 +0\\.6374[0-9]*\nbackground_model +ratio"
  sky --lat 47.45 --lon 8.56 --time 2026-12-13T16:00Z --sky overcast --background-model ratio:0.1)
caligo_cli_test(sky_background_bad 2 "--background-model: background model 'dusk': expected overcast-horizon, uniform or ratio:K"
  sky --lat 47.45 --lon 8.56 --time 2026-12-13T16:00Z --background-model dusk)
caligo_cli_test(sky_airless 0 "sun\\.elevation_deg +39\\.87"
  sky --lat 39.742476 --lon -105.1786 --time 2003-10-17T12:30:30-07:00 --elevation 1830.14m
      --pressure 0hPa --delta-t 67)
caligo_cli_test(sky_series_csv 0 "^time,sun_azimuth_deg[^\n]*(\n2026-12-13T1[5-7]:[0-9]0:00Z,[^\n]*){13}$"
  sky --lat 47.45 --lon 8.56 --from 2026-12-13T15:30Z --to 2026-12-13T17:30Z --step 10min --csv)
caligo_cli_test(sky_series_json 0 "\"time\": \"2026-12-13T15:40:00\\.000Z\""
  sky --lat 47.45 --lon 8.56 --from 2026-12-13T15:30Z --to 2026-12-13T15:40Z --step 10min --json)
caligo_cli_test(rvr_inverse_sky 0 "\"background_luminance_cd_m2\""
  rvr inverse --rvr 550m --lat 47.45 --lon 8.56 --time 2026-12-13T16:00Z --sky thin
              --light 10000cd --threshold icao --json)
caligo_cli_test(rvr_table_sky 0 "sky at 2026-12-13T16:00:00\\.000Z"
  rvr table --lat 47.45 --lon 8.56 --time 2026-12-13T16:00Z)

caligo_cli_test(sky_bad_lat 2 "--lat: 91 is outside -90\\.\\.90 degrees"
  sky --lat 91 --lon 0 --time 2026-12-13T16:00Z)
caligo_cli_test(sky_bad_lon 2 "--lon: -181 is outside"
  sky --lat 0 --lon -181 --time 2026-12-13T16:00Z)
caligo_cli_test(sky_bad_time 2 "--time: time 'yesterday'"
  sky --lat 0 --lon 0 --time yesterday)
caligo_cli_test(sky_time_without_zone 2 "missing zone designator"
  sky --lat 0 --lon 0 --time 2026-12-13T16:00:00)
caligo_cli_test(sky_no_time 2 "--time: required"
  sky --lat 0 --lon 0)
caligo_cli_test(sky_zero_step 2 "--step: duration '0min' must be finite and greater than zero"
  sky --lat 0 --lon 0 --from 2026-12-13T15:30Z --to 2026-12-13T17:30Z --step 0min)
caligo_cli_test(sky_negative_step 2 "--step: .*greater than zero"
  sky --lat 0 --lon 0 --from 2026-12-13T15:30Z --to 2026-12-13T17:30Z --step -5min)
caligo_cli_test(sky_too_many_rows 2 "rows exceed the limit of 1e6"
  sky --lat 0 --lon 0 --from 2026-01-01T00:00Z --to 2027-01-01T00:00Z --step 1s)
caligo_cli_test(sky_backwards 2 "--to: .* is before --from"
  sky --lat 0 --lon 0 --from 2026-12-13T17:30Z --to 2026-12-13T15:30Z --step 10min)
caligo_cli_test(sky_bad_condition 2 "--sky: sky condition 'cloudy'"
  sky --lat 0 --lon 0 --time 2026-12-13T16:00Z --sky cloudy)
caligo_cli_test(sky_pressure_without_unit 2 "--pressure: '820' has no unit"
  sky --lat 0 --lon 0 --time 2026-12-13T16:00Z --pressure 820)
caligo_cli_test(sky_absolute_zero 2 "--temperature: .*absolute zero"
  sky --lat 0 --lon 0 --time 2026-12-13T16:00Z --temperature -300C)
caligo_cli_test(rvr_background_and_sky 2 "not both"
  rvr inverse --rvr 550m --background 1cd/m2 --lat 0 --lon 0 --time 2026-12-13T16:00Z
              --light 10000cd --threshold icao)

# caligo schedule.
caligo_cli_test(schedule_default 0 "lights_total +1103"
  schedule)
caligo_cli_test(schedule_cat_i_json 0 "\"edge\": 7[0-3][0-9]\\.[0-9]+"
  schedule --rvr 2400ft --eye-distance 0 --json)
caligo_cli_test(schedule_approach 0 "\"approach\": [1-9][0-9]+"
  schedule --rvr 1800ft --eye-distance 1km --json)
caligo_cli_test(schedule_eye 0 "conditions\\.eye\\.heading_deg +280"
  schedule --eye 1477,-260,20 --heading 280 --pitch -3)
caligo_cli_test(schedule_sky 0 "\"background_luminance_cd_m2\""
  schedule --time 2026-12-13T16:00Z --sky overcast --json)
caligo_cli_test(schedule_one_channel 0 "\"name\": \"centre\""
  schedule --channels 1 --json)
add_test(NAME cli.schedule_dump_lights
  COMMAND ${EXPECT} 0 "\"visibility_ratio\"" -- bash -c
    "$<TARGET_FILE:caligo> schedule --dump-lights ${CMAKE_CURRENT_BINARY_DIR}/dump.json > /dev/null && head -c 400 ${CMAKE_CURRENT_BINARY_DIR}/dump.json")
add_test(NAME cli.schedule_threads_do_not_change_output
  COMMAND ${EXPECT} 0 "" -- bash -c
    "diff <($<TARGET_FILE:caligo> schedule --json --rvr 2400ft --dump-lights ${CMAKE_CURRENT_BINARY_DIR}/t1.json --threads 1 | grep -v dump_lights) <($<TARGET_FILE:caligo> schedule --json --rvr 2400ft --dump-lights ${CMAKE_CURRENT_BINARY_DIR}/t4.json --threads 4 | grep -v dump_lights) && cmp ${CMAKE_CURRENT_BINARY_DIR}/t1.json ${CMAKE_CURRENT_BINARY_DIR}/t4.json")
caligo_cli_test(schedule_eye_without_heading 2 "--heading: required with --eye"
  schedule --eye 0,0,10)
caligo_cli_test(schedule_bad_eye 2 "--eye: '1,2' is not x,y,z"
  schedule --eye 1,2 --heading 10)
caligo_cli_test(schedule_both_eyes 2 "not both"
  schedule --eye 0,0,10 --heading 10 --eye-distance 100m)
caligo_cli_test(schedule_negative_eye_distance 2 "--eye-distance: eye distance must lie in 0"
  schedule --eye-distance -5m)
caligo_cli_test(schedule_missing_scene 2 "--scene: /nonexistent.toml: cannot open the scene file"
  schedule --scene /nonexistent.toml)
caligo_cli_test(schedule_bad_scene 2 "--scene: .*bad_scene.toml:6: key 'lenght_m' is not part of the format"
  schedule --scene ${DATA}/bad_scene.toml)
caligo_cli_test(schedule_zero_rvr 2 "--rvr: '0ft': a length must be greater than zero"
  schedule --rvr 0ft)
caligo_cli_test(schedule_unknown_runway 2 "--runway: the scene has no runway end '99'"
  schedule --runway 99)
caligo_cli_test(schedule_lat_without_time 2 "give --time too"
  schedule --lat 47 --lon 8)
caligo_cli_test(schedule_bad_step 2 "--step"
  schedule --step 0)

# caligo display-threshold: the paper's check on the default display.
caligo_cli_test(display_threshold_faa 0 "threshold_luminance_cd_m2 +12\\.54"
  display-threshold --background 8cd/m2 --size-arcmin 5 --threshold faa)
caligo_cli_test(display_threshold_icao 0 "\"threshold_luminance_cd_m2\": 8\\.47[0-9]*,\n +\"background_drive\""
  display-threshold --background 8cd/m2 --threshold icao --night-switch 2fL --json)
caligo_cli_test(display_threshold_unreachable 0 "threshold_reachable +false"
  display-threshold --background 19cd/m2 --size-arcmin 1 --threshold faa)
caligo_cli_test(display_missing_file 2 "--display: /nonexistent.toml: cannot open the display file"
  display-threshold --display /nonexistent.toml --background 8cd/m2)
caligo_cli_test(display_no_background 2 "--background is required"
  display-threshold)

# caligo render: one frame of the raster path, channels side by side.
set(RENDER_OUT ${CMAKE_CURRENT_BINARY_DIR}/render)
file(MAKE_DIRECTORY ${RENDER_OUT})
caligo_cli_test(render_summary 0 "width +960\nheight +200\n.*raster_lights +[1-9][0-9]*\nclipped_lights +[0-9]+\n"
  render --display ${DATA}/small_display.toml --all-raster --eye-distance 300m --rvr 550m
  --out ${RENDER_OUT}/summary.png)
caligo_cli_test(render_json_keys 0 "\"width\": 320,.*\"peak_cd_m2\": .*\"background_cd_m2\": .*\"raster_lights\": .*\"clipped_lights\": .*\"stage_s\": \\{.*\"surfaces\": .*\"lights\": .*\"video\""
  render --display ${DATA}/small_display.toml --channels 1 --background 300cd/m2 --json
  --out ${RENDER_OUT}/day.png --exr ${RENDER_OUT}/day.exr)
add_test(NAME cli.render_deterministic COMMAND ${EXPECT} 0 "identical" -- bash -c "$<TARGET_FILE:caligo> render --display ${DATA}/small_display.toml --all-raster --frame 3 --out ${RENDER_OUT}/a.png >/dev/null && $<TARGET_FILE:caligo> render --display ${DATA}/small_display.toml --all-raster --frame 3 --out ${RENDER_OUT}/b.png >/dev/null && cmp ${RENDER_OUT}/a.png ${RENDER_OUT}/b.png && echo identical")
# render --background-exr: the lights over an image generator's frame of caligo's own surfaces
# give the same video byte for byte, another frame other video; wrong sizes and layers refused.
add_test(NAME cli.render_background_exr
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/render_background_exr.sh $<TARGET_FILE:caligo>
                 ${DATA} ${RENDER_OUT}/background_exr)
caligo_cli_test(render_needs_out 2 "--out is required"
  render --display ${DATA}/small_display.toml)
caligo_cli_test(render_unwritable 2 "PNG /nonexistent-dir/f\\.png: cannot write"
  render --display ${DATA}/small_display.toml --channels 1 --out /nonexistent-dir/f.png)
caligo_cli_test(render_bad_display 2 "--display: /nonexistent\\.toml"
  render --display /nonexistent.toml --out ${RENDER_OUT}/x.png)
caligo_cli_test(render_bad_samples 2 "--samples"
  render --samples 9 --out ${RENDER_OUT}/x.png)

# caligo calligraphic and caligo ilda.
caligo_cli_test(calligraphic_summary 0 "points +[1-9][0-9]*\nshed_to_raster +[0-9]+\n.*budget_s +0\\.0025\nused_s +0\\.000[0-9]+\nslew_s .*dwell_s .*settle_s .*max_code +[0-9]+\nmin_code +[0-9]+"
  calligraphic)
caligo_cli_test(calligraphic_json_ilda 0 "\"points\": [1-9][0-9]*,.*\"ilda\": "
  calligraphic --eye-distance 1km --json --ilda ${RENDER_OUT}/field.ild)
caligo_cli_test(ilda_info_pattern 0 "frames +1\npoints +1191\nblanked +467\nformat +0"
  ilda info ${DATA}/ILDA12K.ild)
caligo_cli_test(ilda_info_json 0 "\"points\": 1191,\n +\"blanked\": 467"
  ilda info ${DATA}/ILDA12K.ild --json)
caligo_cli_test(ilda_info_missing 2 "/nonexistent\\.ild: cannot open the ILDA file"
  ilda info /nonexistent.ild)
caligo_cli_test(ilda_info_not_ilda 2 "not an ILDA section"
  ilda info ${DATA}/small_display.toml)
caligo_cli_test(calligraphic_no_table 2 "--display: .*small_display\\.toml has no \\[calligraphic\\] table"
  calligraphic --display ${DATA}/small_display.toml)

# caligo projectord and caligo send, over loopback TCP.
add_test(NAME cli.projector_session
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/projector_session.sh $<TARGET_FILE:caligo>
                 ${CMAKE_CURRENT_BINARY_DIR}/projector_session)
set_tests_properties(cli.projector_session PROPERTIES TIMEOUT 60)
add_test(NAME cli.projector_versions_session
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/projector_versions_session.sh $<TARGET_FILE:caligo>
                 ${CMAKE_CURRENT_BINARY_DIR}/projector_versions_session
                 ${DATA}/hybrid_raised_black.toml)
set_tests_properties(cli.projector_versions_session PROPERTIES TIMEOUT 120)
caligo_cli_test(projectord_bad_version 2 "--max-version: Value 3 not in range 1 to 2"
  projectord --max-version 3)
add_test(NAME cli.projector_lossy_session
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/projector_lossy_session.sh $<TARGET_FILE:caligo>
                 ${CMAKE_CURRENT_BINARY_DIR}/projector_lossy_session)
set_tests_properties(cli.projector_lossy_session PROPERTIES TIMEOUT 60)
add_test(NAME cli.projector_usb_session
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/projector_usb_session.sh $<TARGET_FILE:caligo>
                 ${CMAKE_CURRENT_BINARY_DIR}/projector_usb_session)
set_tests_properties(cli.projector_usb_session PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77
  ENVIRONMENT "ASAN_OPTIONS=verify_asan_link_order=0:detect_leaks=0")
caligo_cli_test(send_bad_projector 2 "--projector: give tcp://HOST:PORT, usb://VVVV:PPPP, etherdream://HOST\\[:PORT\\] or helios://\\[NAME\\]"
  send --projector serial:///dev/ttyS0)
caligo_cli_test(send_no_ether_dream 2 "--projector: TCP 127.0.0.1:1: connect: Connection refused"
  send --projector etherdream://127.0.0.1:1)
caligo_cli_test(send_no_helios 2 "--projector: Helios \\(USB 1209:e500\\): no such device"
  send --projector helios://)
caligo_cli_test(projectord_helios_needs_umockdev 2 "--helios: the emulated USB device needs umockdev"
  projectord --helios)
caligo_cli_test(projectord_composite_needs_dac 2 "--composite-out goes with --etherdream or --helios"
  projectord --composite-out x.exr)
caligo_cli_test(projectord_unplug_needs_helios 2 "--unplug-after-bytes goes with --helios"
  projectord --unplug-after-bytes 10)
caligo_cli_test(send_bad_usb_ids 2 "--projector: 'zz:1': give the USB ids as VVVV:PPPP"
  send --projector usb://zz:1)
caligo_cli_test(send_no_usb_device 2 "--projector: USB 1209:beef: no such device"
  send --projector usb://1209:beef)
caligo_cli_test(projectord_usb_needs_umockdev 2 "needs umockdev: run 'umockdev-wrapper caligo projectord"
  projectord --usb-vid 1209 --usb-pid 0001)
caligo_cli_test(projectord_usb_half_ids 2 "--usb-vid and --usb-pid go together"
  projectord --usb-vid 1209)
caligo_cli_test(send_nobody_listening 2 "--projector: TCP 127\\.0\\.0\\.1:1: connect:"
  send --projector tcp://127.0.0.1:1)
caligo_cli_test(projectord_not_loopback 2 "--listen: 0\\.0\\.0\\.0 is not loopback"
  projectord --listen 0.0.0.0:7700)

# caligo emulate, check and demo: the emulated hybrid display and its verifier.
set(EMU_OUT ${CMAKE_CURRENT_BINARY_DIR}/emulate)
file(MAKE_DIRECTORY ${EMU_OUT})
caligo_cli_test(emulate_json_keys 0 "\"mode\": \"split\",\n +\"raster_lights\": [1-9][0-9]*,\n +\"calligraphic_lights\": [1-9][0-9]*,.*\"beam_used_s\": .*\"stage_s\": \\{.*\"emulate\": .*\"exr\": "
  emulate --channels 1 --mode split --rvr 1200ft --json --exr ${EMU_OUT}/mixed.exr --png ${EMU_OUT}/mixed.png)
caligo_cli_test(emulate_all_raster 0 "raster_lights +[1-9][0-9]*\ncalligraphic_lights +0\n"
  emulate --channels 1 --mode raster --exr ${EMU_OUT}/raster.exr)
caligo_cli_test(emulate_bad_mode 2 "--mode: vector not in"
  emulate --mode vector --exr ${EMU_OUT}/x.exr)
caligo_cli_test(emulate_needs_exr 2 "--exr is required" emulate)
caligo_cli_test(emulate_no_projector 2 "--display: .*small_display\\.toml has no \\[calligraphic\\] table"
  emulate --display ${DATA}/small_display.toml --exr ${EMU_OUT}/x.exr)
caligo_cli_test(emulate_unwritable 2 "/nonexistent-dir/x\\.exr"
  emulate --channels 1 --exr /nonexistent-dir/x.exr)
caligo_cli_test(check_passes 0 "\"modes\": \\{\n +\"raster\": \\{\n +\"farthest_visible_m\": \\{.*\"lights_seen\": [1-9][0-9]*,.*\"max_energy_error\": 0\\.00[0-9]+.*\"pass\": true\n"
  check --channels 1 --rvr 1800ft --background 1000cd/m2 --json)
# The instrument told its edge lights give 30 000 cd when the airport's give 10 000: the display
# shows the lights fading well short of the RVR, and the check says so.
add_test(NAME cli.check_lights_json
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_lights.py $<TARGET_FILE:caligo>)
caligo_cli_test(check_fails_on_wrong_instrument 1 "\"pass\": false"
  check --channels 1 --rvr 1200ft --light 30kcd --json)
caligo_cli_test(check_unwritable_report 2 "--report: cannot write /nonexistent-dir/r\\.html"
  check --channels 1 --report /nonexistent-dir/r.html)
add_test(NAME cli.report_in_browser
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/report_in_browser.sh $<TARGET_FILE:caligo>
                 ${CMAKE_CURRENT_BINARY_DIR}/report_in_browser)
set_tests_properties(cli.report_in_browser PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77)
caligo_cli_test(demo_table 0 "CAT I by night +1800 ft .*pass\n.*CAT IIIa by day +700 ft .*pass\n"
  demo --out ${EMU_OUT}/demo)
set_tests_properties(cli.demo_table PROPERTIES TIMEOUT 900 COST 900)
caligo_cli_test(demo_bad_threshold 2 "--threshold: nasa not in" demo --threshold nasa)
caligo_cli_test(demo_custom_needs_calibration 2 "--calibration: the custom threshold model needs"
  demo --threshold custom --out ${EMU_OUT}/demo_custom)

# caligo run: three channels against three projectors (TCP, TCP, USB), the approach to touchdown.
add_test(NAME cli.run_session
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_session.sh $<TARGET_FILE:caligo>
                 ${CMAKE_CURRENT_BINARY_DIR}/run_session)
set_tests_properties(cli.run_session PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77
  ENVIRONMENT "ASAN_OPTIONS=verify_asan_link_order=0:detect_leaks=0")
# The same on a loaded machine, stopped by SIGINT: no silent loss, the beam blanked.
add_test(NAME cli.run_loaded_sigint
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_loaded.sh $<TARGET_FILE:caligo>
                 ${CMAKE_CURRENT_BINARY_DIR}/run_loaded)
set_tests_properties(cli.run_loaded_sigint PROPERTIES TIMEOUT 60 RUN_SERIAL TRUE
  ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
caligo_cli_test(run_help 0 "--approach-from.*--projector.*--log" run --help)
caligo_cli_test(step_per_circuit 0 "\"circuit_steps\": \\{[^}]*\"edge\": 4,[^}]*\"approach\": 5,[^}]*\"centreline\": 3,[^}]*\"tdz\": 3"
  schedule --step approach=5,edge=4,centreline=3,tdz=3 --json)
caligo_cli_test(step_unknown_circuit 2 "--step: 'taxiway=3': no circuit 'taxiway' \\(the scene's: edge, approach"
  schedule --step taxiway=3)
caligo_cli_test(step_out_of_range 2 "--step: 'tdz=6': a light step is 1\\.\\.5" schedule --step tdz=6)
caligo_cli_test(run_bad_rate 2 "--rate: .*unknown unit" run --rate 60fps --frames 2)
caligo_cli_test(run_too_many_projectors 2 "--projector: 2 projectors for 1 channels"
  run --channels 1 --frames 2 --projector tcp://127.0.0.1:1 --projector tcp://127.0.0.1:2)
caligo_cli_test(run_fixed_eye_needs_frames 2 "--frames: the eye is fixed"
  run --eye-distance 1km)
caligo_cli_test(run_bad_timeline 2 "--timeline: /nonexistent.toml: cannot read"
  run --timeline /nonexistent.toml --frames 2)
caligo_cli_test(run_no_projector 0 "frames +3\n.*lists_committed +0"
  run --frames 3 --approach-from 500m)

# caligo sky: the sun's and moon's topocentric positions and the moon's illuminated fraction at
# 24 dates and places, against PyEphem (python3-ephem).
add_test(NAME cli.sky_against_pyephem
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ephemeris_check.py $<TARGET_FILE:caligo>)
set_tests_properties(cli.sky_against_pyephem PROPERTIES SKIP_RETURN_CODE 77)
# caligo scene info: the scene's origin and its runway ends on the Earth, against PROJ.
add_test(NAME cli.scene_info_against_proj
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scene_geodesy.py $<TARGET_FILE:caligo>)
set_tests_properties(cli.scene_info_against_proj PROPERTIES SKIP_RETURN_CODE 77)
caligo_cli_test(scene_info_json 0 "\"origin\": \\{\n +\"lat\": 47\\.45,\n +\"lon\": 8\\.56,\n +\"elevation_m\": 430\\.0\n +\\},\n +\"runways\": \\[\n +\\{\n +\"designators\": \\[\n +\"28\",\n +\"10\""
  scene info --json)
caligo_cli_test(scene_info_needs_subcommand 2 "subcommand" scene)
caligo_cli_test(scene_info_missing_file 2 "--scene: /nonexistent\\.toml" scene info --scene /nonexistent.toml)

# Real airports from X-Plane's apt.dat (docs/apt-dat.md): the fixtures' runways against PROJ's
# geodesic and their lights per kind against the layout table, counted apart.
set(APT ${DATA}/apt)
add_test(NAME cli.apt_dat_against_proj
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/apt_dat_check.py $<TARGET_FILE:caligo>
                 ${APT}/fixture_1000.dat ${APT}/fixture_1200.dat)
set_tests_properties(cli.apt_dat_against_proj PROPERTIES SKIP_RETURN_CODE 77)
# The verifier on a real-world-like airport: night, day, and the other end in low visibility.
caligo_cli_test(check_apt_dat_night 0 "\"pass\": true"
  check --scene ${APT}/fixture_1000.dat:XKLA:16 --rvr 1200ft --json)
caligo_cli_test(check_apt_dat_day 0 "\"pass\": true"
  check --scene ${APT}/fixture_1000.dat:XKLA:16 --rvr 550m --time 2026-06-21T11:00Z --json)
caligo_cli_test(check_apt_dat_calvert 0 "\"pass\": true"
  check --scene ${APT}/fixture_1200.dat:XCVT:05 --rvr 300m --json)
caligo_cli_test(apt_dat_bad_row 2 "bad_row\\.dat:5: row 100: end 1 latitude '47\\.1x' is not a number"
  scene info --scene ${APT}/bad_row.dat:XBAD)
caligo_cli_test(apt_dat_truncated 2 "truncated\\.dat:6: the file ends without its closing 99 row"
  scene info --scene ${APT}/truncated.dat:XCUT)
caligo_cli_test(apt_dat_no_airport 2 "fixture_1000\\.dat: no airport 'XNON' in the file"
  scene info --scene ${APT}/fixture_1000.dat:XNON)
caligo_cli_test(apt_dat_no_runway_end 2 "airport XKLA has no runway end '99' \\(its ends: 16, 34, 10, 28\\)"
  scene info --scene ${APT}/fixture_1000.dat:XKLA:99)
caligo_cli_test(apt_dat_radius_needs_point 2 "give --within DISTANCE and --of LAT,LON"
  scene info --scene ${APT}/fixture_1000.dat:*)
# Every airport within 60 km of a point: XKLA, XSML and the heliport XHEL (placed by its helipad):
# 1691 + 127 + its beacon's 3 lights.
caligo_cli_test(apt_dat_within 0 "\"designator\": \"XSML/09\".*\"lights\": 1821"
  scene info --scene ${APT}/fixture_1000.dat:* --within 60km --of 46.95,7.6 --json)
# A third-party Ether Dream client (npm's @laser-dac/ether-dream, installed by scripts/test.sh
# into build/npm) streams to the emulated DAC: exactly its points, at its rate.
set(CALIGO_NPM_PREFIX ${PROJECT_SOURCE_DIR}/build/npm CACHE PATH
    "where scripts/test.sh installs the npm packages the tests drive caligo with")
add_test(NAME cli.ether_dream_npm_client
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ether_dream_npm.sh $<TARGET_FILE:caligo>
                 ${CALIGO_NPM_PREFIX} ${CMAKE_CURRENT_BINARY_DIR}/ether_dream_npm)
set_tests_properties(cli.ether_dream_npm_client PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 60)
# caligo's laser DAC back ends: send --projector etherdream:// and helios:// against the emulated
# DACs, the points they drew against the calligraphic field, the flow control, a DAC that stops,
# goes silent or is pulled out.
add_test(NAME cli.ether_dream_send
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/laser_dac_send.py $<TARGET_FILE:caligo>
                 ${CMAKE_CURRENT_SOURCE_DIR}/../data/laser_display.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/ether_dream_send etherdream)
set_tests_properties(cli.ether_dream_send PROPERTIES TIMEOUT 120)
add_test(NAME cli.helios_send
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/laser_dac_send.py $<TARGET_FILE:caligo>
                 ${CMAKE_CURRENT_SOURCE_DIR}/../data/laser_helios.toml
                 ${CMAKE_CURRENT_BINARY_DIR}/helios_send helios)
set_tests_properties(cli.helios_send PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77
  ENVIRONMENT "ASAN_OPTIONS=verify_asan_link_order=0:detect_leaks=0")
add_test(NAME cli.scene_import
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/scene_import.sh $<TARGET_FILE:caligo>
                 ${APT}/fixture_1000.dat ${CMAKE_CURRENT_BINARY_DIR}/scene_import)

# caligo ig: a CIGI host against the image generator on loopback (tests/cli/ig_session.py).
foreach(case approach malformed free behind modes channels)
  add_test(NAME cli.ig_${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ig_session.py $<TARGET_FILE:caligo>
                   ${CMAKE_CURRENT_BINARY_DIR}/ig_${case} ${case})
  set_tests_properties(cli.ig_${case} PROPERTIES TIMEOUT 180 SKIP_RETURN_CODE 77
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endforeach()
caligo_cli_test(ig_help 0 "--cigi-port.*--host-port.*--bind.*--sync.*--channel.*--projector.*--frames.*--log"
  ig --help)
caligo_cli_test(ig_not_loopback 2 "--bind: 0\\.0\\.0\\.0 is not loopback; add --allow-remote"
  ig --bind 0.0.0.0 --frames 1)
caligo_cli_test(ig_bad_sync 2 "--sync: sometimes not in" ig --sync sometimes)
caligo_cli_test(ig_channel_out_of_layout 2 "--channel: 3 of 2 channels" ig --channels 2 --channel 3)
caligo_cli_test(ig_refuses_an_eye 2 "--eye: the host places the eye" ig --eye-distance 1km)
caligo_cli_test(cigi_host_bad_to 2 "--to: 'nowhere' is not HOST:PORT" cigi-host --to nowhere --frames 1)
caligo_cli_test(cigi_host_help 0 "--to.*--approach-from.*--visibility.*--time.*--pace" cigi-host --help)

# caligo view: scripted sessions in a hidden window on an X server of their own (xvfb-run, Mesa's
# llvmpipe), and the errors without one. No xvfb-run: the tests fail (the test command installs
# it).
find_program(XVFB_RUN xvfb-run)
foreach(case session timeline refine errors)
  if(XVFB_RUN)
    add_test(NAME cli.view_${case}
             COMMAND ${XVFB_RUN} -a -s "-screen 0 1920x1200x24" /usr/bin/python3
                     ${CMAKE_CURRENT_SOURCE_DIR}/view_session.py $<TARGET_FILE:caligo>
                     ${CMAKE_CURRENT_BINARY_DIR}/view_${case} ${case})
  else()
    add_test(NAME cli.view_${case} COMMAND ${CMAKE_COMMAND} -E false)
  endif()
  set_tests_properties(cli.view_${case} PROPERTIES TIMEOUT 600 COST 500
                       ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endforeach()
add_test(NAME cli.view_no_display
         COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY
                 ${EXPECT} 2 "no display to open a window on.*xvfb-run" -- $<TARGET_FILE:caligo>
                 view --offscreen)
if(XVFB_RUN)
  # A GL that offers less than 3.3 (Mesa told to report 3.0): a clear error, exit 2.
  add_test(NAME cli.view_old_gl
           COMMAND ${CMAKE_COMMAND} -E env MESA_GL_VERSION_OVERRIDE=3.0 MESA_GLSL_VERSION_OVERRIDE=130
                   ${XVFB_RUN} -a ${EXPECT} 2 "no OpenGL 3.3 core context.*needs OpenGL 3.3" --
                   $<TARGET_FILE:caligo> view --offscreen)
  # Fog with height is the CPU path's: the GPU path says so instead of drawing one sigma.
  add_test(NAME cli.view_fog_refused
           COMMAND ${XVFB_RUN} -a ${EXPECT} 2 "fog with height \\(--fog-top\\) is drawn by the CPU path" --
                   $<TARGET_FILE:caligo> view --offscreen --fog-top 30m)
else()
  add_test(NAME cli.view_old_gl COMMAND ${CMAKE_COMMAND} -E false)
  add_test(NAME cli.view_fog_refused COMMAND ${CMAKE_COMMAND} -E false)
endif()
set_tests_properties(cli.view_no_display cli.view_old_gl cli.view_fog_refused PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
# --light-overrides on a pipeline command: the instrument assumes the refined edge lights.
caligo_cli_test(light_overrides_instrument 0 "\"instrument_light_cd\": 20000\\.0"
  schedule --json --light-overrides ${DATA}/lights_edge_20kcd.toml)
caligo_cli_test(light_overrides_missing 2 "--light-overrides: /nonexistent\\.toml: cannot open"
  schedule --light-overrides /nonexistent.toml)
# Fog with height: the RVR fixes sigma at the instrument; in the layer that is the layer's sigma,
# in a linear transition (2 m top, 2 m deep, instrument at 2.5 m: a quarter of the way up) it is
# sigma_air + (sigma_fog - sigma_air) * 0.75, so sigma_fog = 3.0e-4 + (0.0701626 - 3.0e-4) / 0.75.
caligo_cli_test(fog_layer 0 "\"fog_sigma_per_m\": 0\\.070162587"
  schedule --json --rvr 600ft --fog-top 30m --fog-transition-depth 12m)
caligo_cli_test(fog_instrument_in_transition 0 "\"fog_sigma_per_m\": 0\\.0934502"
  schedule --json --rvr 600ft --fog-top 2m --fog-transition linear --fog-transition-depth 2m)
caligo_cli_test(fog_air_thicker 2 "--rvr: fog: the air above the layer \\(sigma 0\\.299573 /m\\) is thicker"
  schedule --rvr 600ft --fog-top 30m --fog-air-visibility 10m)
caligo_cli_test(fog_instrument_above 2 "--rvr: .*the instrument stands in the clear air above"
  schedule --fog-top 1m --fog-transition linear --fog-transition-depth 1m)
caligo_cli_test(fog_bad_top 2 "--fog-top: '0m': a length must be greater than zero"
  schedule --fog-top 0m)
caligo_cli_test(view_help 0 "--display.*--timeline.*--mode.*--offscreen.*--script.*--screenshot"
  view --help)
caligo_cli_test(view_bad_script 2 "--script: /nonexistent\\.script: cannot read"
  view --script /nonexistent.script)
caligo_cli_test(view_bad_window 2 "--window: must be WIDTHxHEIGHT" view --window big)

# The Part 60 visual tests (docs/qtg.md): the VGS against its hand calculation and tolerances in
# every mode, the layered fog's slant range, feature recognition at 5 sm and 1 sm, the side-view
# report, a 200-case matrix in 4 shards merged (the same report as one run), bad input.
foreach(case vgs layered features report matrix errors)
  add_test(NAME cli.qtg_${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/qtg_session.py $<TARGET_FILE:caligo> ${case})
endforeach()
set_tests_properties(cli.qtg_matrix cli.qtg_features PROPERTIES COST 500)
caligo_cli_test(qtg_help 0 "vgs.*features" qtg --help)
# docs/aircraft-format.md's example is the default aircraft: the same segment.
caligo_cli_test(qtg_aircraft_file 0 "\"vgs_near_m\": 114\\.47889"
  qtg vgs --json --aircraft ${DATA}/aircraft_narrow_body.toml)

# Outputs held byte for byte to recorded hashes (tests/data/golden_outputs.sha256): the demo's
# files, check, render, calligraphic and schedule. A plain build only: the sanitizers' builds run
# the same code more slowly, and the fuzz build is not a user's.
if(NOT CALIGO_SANITIZE AND NOT CALIGO_FUZZ)
  add_test(NAME cli.golden_outputs
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/golden_outputs.sh $<TARGET_FILE:caligo> ${DATA}
                   ${CMAKE_CURRENT_BINARY_DIR}/golden_outputs ${DATA}/golden_outputs.sha256)
  set_tests_properties(cli.golden_outputs PROPERTIES TIMEOUT 600 COST 600)
endif()

# Each display file read once per command (host/display_setup.hpp): the opens counted by strace.
add_test(NAME cli.display_opens
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/display_opens.sh $<TARGET_FILE:caligo> ${DATA}
                 ${CMAKE_CURRENT_BINARY_DIR}/display_opens)
set_tests_properties(cli.display_opens PROPERTIES TIMEOUT 300)
