# cmake -P script: install this build into a scratch prefix, check what was installed, build
# the consumer against the install for baseline x86-64, run it, and run the installed mrqp
# from outside the source tree with nothing but the prefix to go on.
#   BUILD_DIR   this build          SOURCE_DIR  the consumer project   WORK_DIR  scratch
#   TREE_DIR    mrqp's source tree  HAVE_SIM, HAVE_LCM  what this build has
file(REMOVE_RECURSE ${WORK_DIR})
# The prefix and the folder the installed mrqp runs in are outside the source tree (the build
# tree is inside it), so that a path of the tree in its output can only be a fault. One
# folder per build tree, removed when the test passes (kept for a look when it fails).
string(MD5 tag "${BUILD_DIR}")
string(SUBSTRING ${tag} 0 10 tag)
set(scratch /tmp/mrqp-install-test-${tag})
file(REMOVE_RECURSE ${scratch})
set(prefix ${scratch}/prefix)
# Whatever the developer's shell has, the installed mrqp must find its data itself.
set(clean_env ${CMAKE_COMMAND} -E env --unset=MRQP_CONFIG_PATH --unset=MRQP_MODEL_PATH
              --unset=MRQP_PLUGIN_PATH --unset=MRQP_LCMTYPES_JAR)
# run(<command...> [WORKING_DIRECTORY dir] [OUTPUT var] [QUIET]): fails the test on a non-zero
# exit; logs the command and, unless QUIET, its output.
function(run)
  cmake_parse_arguments(ARG "QUIET" "WORKING_DIRECTORY;OUTPUT" "" ${ARGN})
  if(NOT ARG_WORKING_DIRECTORY)
    set(ARG_WORKING_DIRECTORY ${WORK_DIR})
  endif()
  execute_process(COMMAND ${ARG_UNPARSED_ARGUMENTS} WORKING_DIRECTORY ${ARG_WORKING_DIRECTORY}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARG_UNPARSED_ARGUMENTS}\n${out}\n${err}")
  endif()
  if(ARG_QUIET)
    message(STATUS "${ARG_UNPARSED_ARGUMENTS}")
  else()
    message(STATUS "${ARG_UNPARSED_ARGUMENTS}\n${out}")
  endif()
  if(ARG_OUTPUT)
    set(${ARG_OUTPUT} "${out}${err}" PARENT_SCOPE)
  endif()
endfunction()
function(expect_file pattern what)
  file(GLOB found ${pattern})
  if(NOT found)
    message(FATAL_ERROR "${what}: nothing matches ${pattern}")
  endif()
endfunction()

file(MAKE_DIRECTORY ${WORK_DIR})
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix} QUIET)

# Versioned shared libraries: the SONAME carries major.minor (SameMinorVersion).
foreach(lib mrqp_core mrqp_sim)
  if(lib STREQUAL "mrqp_sim" AND NOT HAVE_SIM)
    continue()
  endif()
  expect_file(${prefix}/lib*/lib${lib}.so.0.1.0 "versioned ${lib}")
  file(GLOB so ${prefix}/lib*/lib${lib}.so.0.1.0)
  run(readelf -d ${so} OUTPUT dyn QUIET)
  if(NOT dyn MATCHES "Library soname: \\[lib${lib}\\.so\\.0\\.1\\]")
    message(FATAL_ERROR "${so}: SONAME is not lib${lib}.so.0.1:\n${dyn}")
  endif()
endforeach()
# No -march imposed on consumers.
file(GLOB targets_files ${prefix}/lib*/cmake/mrqp/mrqpTargets.cmake)
file(READ ${targets_files} targets)
if(targets MATCHES "-march")
  message(FATAL_ERROR "${targets_files} passes -march on to consumers")
endif()
# Data found by name, in the source tree's layout.
expect_file(${prefix}/share/mrqp/configs/stand.yaml "configs")
expect_file(${prefix}/share/mrqp/demos/box_lift.bvh "demos")
expect_file(${prefix}/share/mrqp/models/mrqp_humanoid/robot.yaml "models")
if(HAVE_LCM)
  expect_file(${prefix}/include/mrqp_lcm/com_t.hpp "generated LCM headers")
  expect_file(${prefix}/share/mrqp/lcmtypes/com_t.lcm "LCM definitions")
  expect_file(${prefix}/share/java/mrqp_lcmtypes.jar "LCM type jar")
  expect_file(${prefix}/lib*/libmrqp_lcm.a "mrqp_lcm library")
  expect_file(${prefix}/bin/mrqp-lcm-spy "mrqp-lcm-spy")
endif()

# The consumer, built for baseline x86-64 (consumer.cpp fails to compile if -march=x86-64-v3
# came from mrqp::core after this flag).
# A sanitized mrqp needs sanitized programs: the runtime must be the first library loaded
# (CMAKE_CXX_FLAGS reach the link line too).
set(consumer_flags -march=x86-64)
if(SANITIZE)
  set(consumer_flags "-march=x86-64 -fsanitize=address,undefined")
endif()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build -G Ninja
    -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS=${consumer_flags}"
    -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${clean_env} ${WORK_DIR}/build/consumer ${WORK_DIR}/build)
# mrqp_add_plugin installs where the package says, beside mrqp's own plugins; NO_INSTALL not.
run(${CMAKE_COMMAND} --install ${WORK_DIR}/build)
expect_file(${prefix}/lib*/mrqp/plugins/libmrqp_plugin_consumer_hello.so "the consumer plugin installed")
expect_file(${prefix}/lib*/mrqp/plugins/libmrqp_plugin_task_com.so "mrqp's plugins")
file(GLOB not_installed ${prefix}/lib*/mrqp/plugins/libmrqp_plugin_consumer_uninstalled.so)
if(not_installed)
  message(FATAL_ERROR "mrqp_add_plugin(... NO_INSTALL) installed ${not_installed}")
endif()
if(HAVE_LCM)
  run(${WORK_DIR}/build/consumer_lcm_messages)
endif()

if(NOT HAVE_SIM)
  file(REMOVE_RECURSE ${scratch})
  return()
endif()
# The installed mrqp, from a folder outside the source and build trees, finds the scenario
# by name, its models and its plugins (the consumer's among them) in the prefix.
set(cwd ${scratch}/cwd)
file(MAKE_DIRECTORY ${cwd})
run(${clean_env} ${prefix}/bin/mrqp plugins WORKING_DIRECTORY ${cwd} OUTPUT plugins QUIET)
if(NOT plugins MATCHES "hello" OR NOT plugins MATCHES "consumer_joint" OR
   NOT plugins MATCHES "consumer_crate" OR plugins MATCHES "${TREE_DIR}/")
  message(FATAL_ERROR "mrqp plugins: the consumer's hello, consumer_joint or consumer_crate "
                      "missing, or a plugin from ${TREE_DIR}:\n${plugins}")
endif()
run(${clean_env} ${prefix}/bin/mrqp run stand --out ${cwd}/stand --set duration=0.5
    --no-snapshots --set "telemetry=[{type: lcm-log}]" WORKING_DIRECTORY ${cwd} OUTPUT ran)
file(READ ${cwd}/stand/summary.json summary)
if(summary MATCHES "${TREE_DIR}/" OR ran MATCHES "${TREE_DIR}/")
  message(FATAL_ERROR "the installed mrqp used files of the source tree ${TREE_DIR}:\n${ran}")
endif()
# A name it does not know: exit 2, naming the folders searched, none in the source tree.
execute_process(COMMAND ${clean_env} ${prefix}/bin/mrqp run no_such_scenario
                WORKING_DIRECTORY ${cwd} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "no_such_scenario.yaml"
   OR NOT err MATCHES "${prefix}/share/mrqp/configs" OR err MATCHES "${TREE_DIR}/")
  message(FATAL_ERROR "mrqp run no_such_scenario: exit ${rc}, expected 2 and the folders "
                      "searched (${prefix}/share/mrqp/configs, none under ${TREE_DIR}):\n${out}${err}")
endif()
# An installed scenario with a demonstration, by name, with the consumer's task type and
# object kind added: cut at 6.6 s, after the first grasp (the run then reports that the
# demonstration did not finish: exit 1), its log carries the transition records.
execute_process(
  COMMAND ${clean_env} ${prefix}/bin/mrqp run box_lift --out ${cwd}/box_lift --no-snapshots
          --set duration=6.6 --set "telemetry=[{type: lcm-log}]"
          --set "objects.crate={kind: consumer_crate, side: 0.15, mass: 0.5, on: ground/Ground, position: [0.2, 0.8]}"
          --set "controller.tasks=[{type: posture, entity: robot, posture: half_sitting, weight: 1, stiffness: 10}, {type: consumer_joint, entity: robot, joint: NECK_P, target: 0.2, weight: 10}]"
  WORKING_DIRECTORY ${cwd} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(READ ${cwd}/box_lift/summary.json box_summary)
if(NOT rc EQUAL 1 OR NOT box_summary MATCHES "did not finish" OR NOT box_summary MATCHES "\"consumer_joint\"")
  message(FATAL_ERROR "mrqp run box_lift with the consumer's plugins: exit ${rc} (expected 1, "
                      "cut before the end), or no consumer_joint task:\n${out}${err}")
endif()
if(HAVE_LCM)
  run(${WORK_DIR}/build/consumer_transitions ${cwd}/box_lift/run.lcmlog
      "LeftHand/box:Left" approach "LeftHand/box:Left" close "LeftHand/box:Left" done
      "RightHand/box:Right" approach --entity crate --task consumer_joint)
  run(${WORK_DIR}/build/consumer_lcm_messages ${cwd}/stand/run.lcmlog)
  run(${WORK_DIR}/build/consumer_lcm_log ${cwd}/stand/run.lcmlog)
  # lcm-spy with the installed jar (not a build tree's), where the tools are present.
  find_program(xvfb_run xvfb-run)
  find_program(lcm_spy lcm-spy)
  if(xvfb_run AND lcm_spy)
    run(${clean_env} ${prefix}/bin/mrqp-lcm-spy --check WORKING_DIRECTORY ${cwd} OUTPUT spy)
    if(NOT spy MATCHES "from ${prefix}/share/java/mrqp_lcmtypes.jar")
      message(FATAL_ERROR "mrqp-lcm-spy did not use the installed jar:\n${spy}")
    endif()
  else()
    message(STATUS "mrqp-lcm-spy --check skipped: xvfb-run or lcm-spy missing")
  endif()
endif()
file(REMOVE_RECURSE ${scratch})
