# The build's warm-up (app/cli/CMakeLists.txt): runs `semshade warm-kernels` and touches STAMP.
# A machine without an OpenCL device still builds: the failure is a warning, no stamp is
# written, and the next build tries again.
execute_process(COMMAND ${SEMSHADE} warm-kernels RESULT_VARIABLE status TIMEOUT 900)
if(status EQUAL 0)
  file(TOUCH ${STAMP})
else()
  message(WARNING "semshade warm-kernels did not finish (${status}); the first render compiles the kernels "
                  "itself (reconfigure with -DSEMSHADE_WARM_KERNELS=OFF to skip this step)")
endif()
