# The test FMUs (docs/fmu.md, tests/python/test_fmu.py): each model header is compiled with the
# one FMI 2.0 implementation (fmi2_model.c) into binaries/linux64/ID.so, put next to its
# modelDescription.xml and zipped into ${CMAKE_BINARY_DIR}/fmus/NAME.fmu. Variants with test
# switches (a missing symbol, a failing instantiation, an fmi2Error, an fmi2Fatal) share a model.
enable_language(C)
set(GAINTUNE_FMU_DIR ${CMAKE_BINARY_DIR}/fmus)
set(fmu_outputs)
function(gaintune_test_fmu name model)
  set(stage ${CMAKE_CURRENT_BINARY_DIR}/${name})
  add_library(fmu_${name} MODULE fmi2_model.c)
  target_compile_definitions(fmu_${name} PRIVATE MODEL_HEADER="${CMAKE_CURRENT_SOURCE_DIR}/${model}.h" ${ARGN})
  target_link_libraries(fmu_${name} PRIVATE m)
  set_target_properties(fmu_${name} PROPERTIES PREFIX "" OUTPUT_NAME ${model} C_VISIBILITY_PRESET hidden
                        LIBRARY_OUTPUT_DIRECTORY ${stage}/binaries/linux64)
  # No sanitizer runtime inside an FMU: it is dlopened by a program that may not have it.
  target_compile_options(fmu_${name} PRIVATE -fno-sanitize=all)
  target_link_options(fmu_${name} PRIVATE -fno-sanitize=all)
  add_custom_command(OUTPUT ${GAINTUNE_FMU_DIR}/${name}.fmu
    COMMAND ${CMAKE_COMMAND} -E make_directory ${GAINTUNE_FMU_DIR}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${model}.xml ${stage}/modelDescription.xml
    COMMAND ${CMAKE_COMMAND} -E rm -f ${GAINTUNE_FMU_DIR}/${name}.fmu
    COMMAND ${CMAKE_COMMAND} -E chdir ${stage} ${CMAKE_COMMAND} -E tar cf ${GAINTUNE_FMU_DIR}/${name}.fmu --format=zip
            modelDescription.xml binaries/linux64/${model}.so
    DEPENDS fmu_${name} ${CMAKE_CURRENT_SOURCE_DIR}/${model}.xml
    COMMENT "Packing the test FMU ${name}.fmu" VERBATIM)
  set(fmu_outputs ${fmu_outputs} ${GAINTUNE_FMU_DIR}/${name}.fmu PARENT_SCOPE)
endfunction()

gaintune_test_fmu(dc_motor dc_motor)
gaintune_test_fmu(oscillator oscillator)
gaintune_test_fmu(pid_loop pid_loop)
gaintune_test_fmu(dc_motor_no_dostep dc_motor OMIT_DOSTEP)
gaintune_test_fmu(oscillator_no_instance oscillator FAIL_INSTANTIATE)
gaintune_test_fmu(oscillator_error oscillator FAIL_AT=5.0)
gaintune_test_fmu(oscillator_fatal oscillator FATAL_AT=5.0)
gaintune_test_fmu(oscillator_exit oscillator EXIT_AT=1.0)
gaintune_test_fmu(oscillator_crash oscillator CRASH_AT=1.0)
gaintune_test_fmu(oscillator_hang oscillator HANG_AT=1.0)
add_custom_target(test_fmus ALL DEPENDS ${fmu_outputs})
