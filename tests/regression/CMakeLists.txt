# Spectral regression tests of this repository. Each case renders a tiny image (16 px wide,
# 1024 spp, six 60 nm spectral bins) of a scene under one model and compares it with its
# reference in references/ by `terrell compare --max` (check.sh). The thresholds beside each
# case are 1.5 times the largest difference between three pairs of renders that differ only in
# the seed (measured when the references were made): a change of the sampler passes, a change
# of the physics by more than the noise does not. `make bless` re-renders every reference on
# purpose; review the images it changes before committing them.
set(TERRELL_REGRESSION_RENDER --width 16 --spp 1024 --spectral 400:700:60 --seed 0)
set(TERRELL_REGRESSION_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(TERRELL_BLESS_COMMANDS "")

# terrell_regression(NAME SCENE "RENDER OPTIONS" METRIC=MAX...)
function(terrell_regression name scene options)
  separate_arguments(opts UNIX_COMMAND "${options}")
  set(reference ${TERRELL_REGRESSION_DIR}/references/${name}.exr)
  set(maxes "")
  foreach(m ${ARGN})
    list(APPEND maxes --max ${m})
  endforeach()
  add_test(NAME Regression.${name}
    COMMAND bash ${TERRELL_REGRESSION_DIR}/check.sh $<TARGET_FILE:terrell> ${reference}
            ${CMAKE_BINARY_DIR}/test-out/regression/${name}.exr ${scene}
            ${TERRELL_REGRESSION_RENDER} ${opts} -- ${maxes}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(Regression.${name} PROPERTIES TIMEOUT 300)
  set(TERRELL_BLESS_COMMANDS ${TERRELL_BLESS_COMMANDS}
      COMMAND $<TARGET_FILE:terrell> render ${scene} ${TERRELL_REGRESSION_RENDER} ${opts} -q
              -o ${reference}
      PARENT_SCOPE)
endfunction()

terrell_regression(materials data/scenes/materials.gltf ""
  rgb.relmse=0.0091 de2000.mean=3.3 de2000.p95=16 spectral.relerr=0.2)
terrell_regression(cornell tests/data/cornell.gltf ""
  rgb.relmse=0.002 de2000.mean=1.12 de2000.p95=2.7 spectral.relerr=0.113)
terrell_regression(cube data/scenes/terrell-cube.gltf ""
  rgb.relmse=0.0017 de2000.mean=1.5 de2000.p95=3.1 spectral.relerr=0.055)
terrell_regression(cube-sfarti2009 data/scenes/terrell-cube.gltf "--model sfarti2009"
  rgb.relmse=0.00092 de2000.mean=1.33 de2000.p95=3.1 spectral.relerr=0.05)
terrell_regression(doppler-spheres data/scenes/doppler-spheres.gltf ""
  rgb.relmse=0.0019 de2000.mean=1.06 de2000.p95=3.4 spectral.relerr=0.136)
terrell_regression(car-headlights data/scenes/car-headlights.gltf ""
  rgb.relmse=0.0083 de2000.mean=0.26 de2000.p95=1.02 spectral.relerr=0.19)
terrell_regression(penrose-contracted-exact data/scenes/penrose-sphere.gltf
  "--geometry contracted --doppler exact"
  rgb.relmse=0.0029 de2000.mean=1.13 de2000.p95=2.8 spectral.relerr=0.092)
terrell_regression(penrose-snapshot-none data/scenes/penrose-sphere.gltf
  "--geometry snapshot --doppler none"
  rgb.relmse=0.0012 de2000.mean=1.31 de2000.p95=3.4 spectral.relerr=0.059)
# arch-flight flies its camera; these switches refuse a moving camera, so the case renders the
# picture it always has: the camera at rest and the whole scene flying at it (the sky and the
# sun with the camera).
terrell_regression(arch-galilean-paper data/scenes/arch-flight.gltf
  "--geometry galilean --doppler paper --camera-velocity 0,0,0 --velocity World=0,0,0.8"
  rgb.relmse=0.00005 de2000.mean=0.81 de2000.p95=2.3 spectral.relerr=0.064)

add_custom_target(bless ${TERRELL_BLESS_COMMANDS}
  DEPENDS terrell
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  COMMENT "Re-rendering the regression references in tests/regression/references/")
