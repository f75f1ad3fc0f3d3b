# Spectral regression tests of this repository. Each case renders a tiny image (16 px wide,
# 1024 spp, six 60 nm spectral bins, with its standard errors) of a scene under one model and
# tests it against its reference in references/ by `terrell compare --statistical` (check.sh):
# Welch's t-test of every 8 x 8 region's X, Y and Z with both images' error bars (docs/physics.md
# 12), at a family false-alarm rate of 1e-3 per case. The reference is rendered at seed 0 and
# the test at seed 1, so that their noise is independent: a change of the sampler or of the
# arithmetic passes, a change of the physics beyond the noise does not. The spectral bins, which
# the statistical test does not read yet, have one fixed bound for every case,
# spectral.relerr <= 0.25 (seed 0 against seed 1 reads 0.02-0.13): a sanity check against a
# broken bin, not a threshold fitted to each case. `make bless`
# re-renders every reference on purpose; review the images it changes before committing them.
set(TERRELL_REGRESSION_RENDER --width 16 --spp 1024 --spectral 400:700:60 --aov stderr)
set(TERRELL_REGRESSION_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(TERRELL_BLESS_COMMANDS "")

# terrell_regression(NAME SCENE "RENDER OPTIONS")
function(terrell_regression name scene options)
  separate_arguments(opts UNIX_COMMAND "${options}")
  set(reference ${TERRELL_REGRESSION_DIR}/references/${name}.exr)
  add_test(NAME Regression.${name}
    COMMAND bash ${TERRELL_REGRESSION_DIR}/check.sh $<TARGET_FILE:terrell> ${reference}
            ${CMAKE_BINARY_DIR}/test-out/regression/${name}.exr ${scene}
            ${TERRELL_REGRESSION_RENDER} --seed 1 ${opts} -- --statistical --alpha 1e-3
            --max spectral.relerr=0.25
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(Regression.${name} PROPERTIES TIMEOUT 300)
  set(TERRELL_BLESS_COMMANDS ${TERRELL_BLESS_COMMANDS}
      COMMAND $<TARGET_FILE:terrell> render ${scene} ${TERRELL_REGRESSION_RENDER} --seed 0 ${opts} -q
              -o ${reference}
      PARENT_SCOPE)
endfunction()

terrell_regression(materials data/scenes/materials.gltf "")
terrell_regression(cornell tests/data/cornell.gltf "")
terrell_regression(cube data/scenes/terrell-cube.gltf "")
terrell_regression(cube-sfarti2009 data/scenes/terrell-cube.gltf "--model sfarti2009")
terrell_regression(doppler-spheres data/scenes/doppler-spheres.gltf "")
terrell_regression(car-headlights data/scenes/car-headlights.gltf "")
terrell_regression(penrose-contracted-exact data/scenes/penrose-sphere.gltf
  "--geometry contracted --doppler exact")
terrell_regression(penrose-snapshot-none data/scenes/penrose-sphere.gltf
  "--geometry snapshot --doppler none")
# arch-flight flies its camera; these switches refuse a moving camera, so the case renders the
# picture it always has: the camera at rest and the whole scene flying at it (the sky and the
# sun with the camera).
terrell_regression(arch-galilean-paper data/scenes/arch-flight.gltf
  "--geometry galilean --doppler paper --camera-velocity 0,0,0 --velocity World=0,0,0.8")

add_custom_target(bless ${TERRELL_BLESS_COMMANDS}
  DEPENDS terrell
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  COMMENT "Re-rendering the regression references in tests/regression/references/")
