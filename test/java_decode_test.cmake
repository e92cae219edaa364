# A real LCM client that is not our C++ code (LCM's Java library with the
# types jar, as lcm-spy uses them) decodes a log of our messages.
execute_process(COMMAND ${WRITER} ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "lcm_log_writer failed: ${rc}")
endif()
execute_process(COMMAND ${JAVA} -cp ${CLASSPATH} DecodeLog ${OUT}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "DecodeLog failed (${rc}): ${err}")
endif()
foreach(expected
    "twist utime=1000 v=0.100,-0.200,0.300 w=-0.400,0.500,-0.600"
    "cloud frame=7 points=5 ooi=2 fx=182.0 z0=0.500"
    "robot q1=0.250 q6=-1.500 stopped=1"
    "status state=2 reason=0 n=12 active_pairs=34 theta=0.0125 quiet_since=3500"
    "params controller=paper json={\"d_0\": 0.01}"
    "robot status mode=2 safety_mode=3 states=42 reason=halted by the arm's protective stop"
    "decoded 6 messages")
  string(FIND "${out}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "DecodeLog output lacks '${expected}':\n${out}")
  endif()
endforeach()
message(STATUS "${out}")
