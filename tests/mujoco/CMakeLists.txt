# Tests of the MuJoCo adapter example (examples/mujoco/: mujoco_env.hpp, the models, kspin-mujoco).
kspin_test_executable(kspin_mujoco_tests PREFIX mujoco SOURCES
  test_models.cpp
  test_environment.cpp
  test_gait.cpp
  LINK kspin_mujoco_adapter)

if(KSPIN_BUILD_EXAMPLES)
  set(mj $<TARGET_FILE:kspin-mujoco>)
  set(ppo ${PROJECT_SOURCE_DIR}/bench/configs/mujoco-ppo.cfg)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/cli)
  file(MAKE_DIRECTORY ${work})
  kspin_cli_test("mujoco-cli: info --json has the sizes, masses and dt" 0
    "\"observation_size\": 11, \"action_size\": 3, \"nq\": 6, \"nv\": 6, \"nu\": 3, \"nbody\": 5, \"total_mass\": 15.82001341, \"timestep\": 0.002, \"frame_skip\": 4, \"dt\": 0.008"
    COMMAND ${mj} info --task hopper --json)
  kspin_cli_test("mujoco-cli: an unknown task" 2 "kspin-mujoco: --task must be swimmer, hopper"
    COMMAND ${mj} info --task crawler)
  kspin_cli_test("mujoco-cli: train -h prints the usage, before a bad option" 0 "^usage: kspin-mujoco train "
    COMMAND ${mj} train --task crawler -h)
  kspin_cli_test("mujoco-cli: an unknown algorithm" 2 "kspin-mujoco: --algo must be ppo, ppo\\+h, ddpg or ddpg\\+h"
    COMMAND ${mj} train --task hopper --algo sac --steps 10 --seeds 1)
  kspin_cli_test("mujoco-cli: --model without --body" 2 "kspin-mujoco: --model needs --body"
    COMMAND ${mj} info --model ${PROJECT_SOURCE_DIR}/examples/mujoco/models/hopper.xml)
  kspin_cli_test("mujoco-cli: a missing model file" 1 "kspin-mujoco: kspin: ${work}/none.xml: no such model file"
    COMMAND ${mj} info --model ${work}/none.xml --body torso)
  kspin_cli_test("mujoco-cli: a malformed model file" 2 "kspin-mujoco: kspin: .*malformed.xml: MuJoCo cannot load the model: .*XML"
    COMMAND ${mj} info --model ${CMAKE_CURRENT_SOURCE_DIR}/data/malformed.xml --body torso)
  kspin_cli_test("mujoco-cli: an unknown body" 2 "no body named 'nose' \\(bodies: torso, thigh, leg, foot\\)"
    COMMAND ${mj} info --model ${PROJECT_SOURCE_DIR}/examples/mujoco/models/hopper.xml --body nose)
  # config.cfg records the body: a name it would read back as another one is refused (issue 26)
  kspin_cli_test("mujoco-cli: a body name config.cfg cannot record" 2
    "kspin-mujoco: --body: the name 'tor#so' has '#', a line break or blanks at an end"
    COMMAND ${mj} train --model ${PROJECT_SOURCE_DIR}/examples/mujoco/models/hopper.xml --body "tor#so" --algo ppo
            --steps 10 --seeds 1)
  kspin_cli_test("mujoco-cli: an unknown config key" 2 "unknown-key.cfg:2: unknown key 'env_gravity'"
    COMMAND ${mj} train --task hopper --algo ppo --steps 10 --seeds 1 --config ${CMAKE_CURRENT_SOURCE_DIR}/data/unknown-key.cfg)
  kspin_cli_test("mujoco-cli: your own model: hopper.xml as a custom task" 0
    "\"env\": \"custom:hopper\", \"task\": \"custom\", \"observation_size\": 11, \"action_size\": 3"
    COMMAND ${mj} info --model ${PROJECT_SOURCE_DIR}/examples/mujoco/models/hopper.xml --body torso --json)
  if(EXISTS /usr/share/mujoco/model/humanoid/humanoid.xml)  # Debian's libmujoco-samples
    kspin_cli_test("mujoco-cli: train on Debian's sample humanoid (--model, --body torso)" 0
      "\"env\": \"custom:humanoid\", \"task\": \"custom\", \"algo\": \"ppo\", \"steps\": 2048, \"seeds\": 1"
      COMMAND ${mj} train --model /usr/share/mujoco/model/humanoid/humanoid.xml --body torso --algo ppo --steps 2048
              --seeds 1 --config ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-ppo.cfg --json)
  endif()
  # 2 seeds of each algorithm on 1 and on 2 threads: the same final returns; then evaluate the run
  foreach(algo ppo ppo+h ddpg ddpg+h)
    string(REPLACE "+" "-" name ${algo})
    add_test(NAME "mujoco-cli: ${algo} on hopper, 2 seeds in 1 and 2 threads agree; evaluate reads the run"
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=${mj} -DALGO=${algo} -DWORK=${work}/${name}
              -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-${name}.cfg
              -P ${CMAKE_CURRENT_SOURCE_DIR}/threads_check.cmake)
  endforeach()
  add_test(NAME "mujoco-cli: a killed training run resumes from its checkpoints to the uninterrupted result"
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/resume_check.sh ${mj} ${ppo} ${work}/resume 12288 --task halfcheetah)
  set_tests_properties("mujoco-cli: a killed training run resumes from its checkpoints to the uninterrupted result"
    PROPERTIES COST 500)  # one of the longest: started early
  # every episode of the table ends in a full contact buffer: the resumed run counts each event once
  add_test(NAME "mujoco-cli: a killed and resumed run reports the simulation failures of an uninterrupted one"
    COMMAND ${CMAKE_COMMAND} -E env MIN_FAILURES=1
            bash ${CMAKE_CURRENT_SOURCE_DIR}/resume_check.sh ${mj} ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-ppo.cfg
            ${work}/resume-failures 3072 --model ${CMAKE_CURRENT_SOURCE_DIR}/data/table.xml --body table)
  # SIGTERM instead of SIGKILL (issue 26): the run stops after its iteration with its checkpoint,
  # exit 143, and the same command continues to the uninterrupted result
  add_test(NAME "mujoco-cli: SIGTERM during training saves the checkpoint; the same command ends as an uninterrupted run"
    COMMAND ${CMAKE_COMMAND} -E env SIGNAL=TERM bash ${CMAKE_CURRENT_SOURCE_DIR}/resume_check.sh ${mj}
            ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-ppo.cfg ${work}/resume-sigterm 6144
            --model ${CMAKE_CURRENT_SOURCE_DIR}/data/table.xml --body table)
  if(KSPIN_WITH_MPI)
    add_test(NAME "mujoco-cli: a 2-rank MPI sweep gives the single-process summary"
      COMMAND ${CMAKE_COMMAND} -DPROGRAM=${mj} -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DWORK=${work}/mpi
              "-DENVIRONMENT=--task swimmer" -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/data/tiny-ppo.cfg
              -P ${PROJECT_SOURCE_DIR}/tests/mpi_check.cmake)
  endif()
endif()

if(KSPIN_BUILD_EXAMPLES)
  # The shipped configurations (bench/configs/mujoco-*.cfg) are accepted: one short run each.
  foreach(config mujoco-ppo mujoco-ppo-table4 mujoco-ddpg mujoco-ddpg-table4 mujoco-ddpg-small)
    if(config MATCHES "ppo")
      set(algo ppo)
      set(steps 1)
    else()
      set(algo ddpg)
      set(steps 1000)
    endif()
    kspin_cli_test("mujoco-cli: bench/configs/${config}.cfg is accepted" 0 "\"algo\": \"${algo}\", \"steps\": ${steps}, \"seeds\": 1"
      COMMAND ${mj} train --task hopper --algo ${algo} --steps ${steps} --seeds 1 --config ${PROJECT_SOURCE_DIR}/bench/configs/${config}.cfg --json)
  endforeach()
endif()

# The H-term sweep's rule, stage 2's choice, its table and --csv (bench/mujoco_sweep.py, issue 27)
# on made-up cells, and its figure (scripts/plot_sweep.sh) where gnuplot is there.
find_program(KSPIN_GNUPLOT gnuplot)
find_program(KSPIN_PYTHON3 python3)
if(KSPIN_PYTHON3)
  set(sweep_plot "")
  if(KSPIN_GNUPLOT)
    set(sweep_plot ${PROJECT_SOURCE_DIR}/scripts/plot_sweep.sh)
  endif()
  add_test(NAME "mujoco-sweep: the rule, stage 2's lambda, the table and the figure of bench/mujoco_sweep.py"
    COMMAND ${KSPIN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_check.py ${PROJECT_SOURCE_DIR}/bench ${sweep_plot})
endif()

# The study's combined figure (scripts/plot_mujoco.sh, gnuplot).
if(KSPIN_GNUPLOT)
  add_test(NAME "mujoco-plot: plot_mujoco.sh draws the 2x3 learning curves, plot_h.sh the H values, plot_filmstrip.sh a gait"
    COMMAND ${CMAKE_COMMAND} -DSCRIPT=${PROJECT_SOURCE_DIR}/scripts/plot_mujoco.sh -DH_SCRIPT=${PROJECT_SOURCE_DIR}/scripts/plot_h.sh
            -DFILMSTRIP_SCRIPT=${PROJECT_SOURCE_DIR}/scripts/plot_filmstrip.sh
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/plot
            -P ${CMAKE_CURRENT_SOURCE_DIR}/plot_check.cmake)
endif()
