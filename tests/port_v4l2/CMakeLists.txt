# Tests of rbslam::port_v4l2 against the fake device (port/v4l2/testing), and the probe CLI.
if(RBSLAM_BARE_METAL OR NOT TARGET rbslam::port_v4l2)
  return()
endif()
rbslam_add_test_suite(port_v4l2 SOURCES
  camera_stream_test.cc
  camera_format_test.cc
  camera_fault_test.cc
  camera_mjpeg_test.cc
  device_info_test.cc
  pixel_convert_test.cc
  fake_device_test.cc
  DEPS rbslam::port_v4l2_testing
)

# The probe CLI: a missing device fails clearly; the hidden --fake mode grabs and writes frames.
if(TARGET rbslam_v4l2_probe)
  set(_probe_script ${CMAKE_CURRENT_SOURCE_DIR}/run_probe.cmake)
  set(_probe_out ${CMAKE_CURRENT_BINARY_DIR}/probe_out)
  add_test(NAME v4l2_probe_missing_device COMMAND ${CMAKE_COMMAND}
    -DPROBE=$<TARGET_FILE:rbslam_v4l2_probe> -DARGS=/dev/does-not-exist -DEXPECT_RC=3
    "-DEXPECT_OUT=/dev/does-not-exist: cannot open: No such file or directory \\(ENOENT\\) \\[NOT_FOUND\\]"
    -P ${_probe_script})
  add_test(NAME v4l2_probe_usage COMMAND ${CMAKE_COMMAND}
    -DPROBE=$<TARGET_FILE:rbslam_v4l2_probe> "-DARGS=--frames;x" -DEXPECT_RC=2
    "-DEXPECT_OUT=usage: rbslam_v4l2_probe DEVICE" -P ${_probe_script})
  add_test(NAME v4l2_probe_fake COMMAND ${CMAKE_COMMAND}
    -DPROBE=$<TARGET_FILE:rbslam_v4l2_probe>
    "-DARGS=/dev/video9;--fake=h264,mjpeg,yuyv;--fake-padding;24;--width;320;--height;240;--frames;5;--out;%OUT_DIR%"
    -DOUT_DIR=${_probe_out}/yuyv -DEXPECT_RC=0
    "-DEXPECT_OUT=H264 .*not usable by rbslam.*sizes: 160x120 320x240 640x480.*stream: +YUYV 320x240, bytesperline 664.*frame +4 +t = 1000.133333 s \\(driver\\).*summary: +5 frames, 30.00 fps"
    "-DEXPECT_FILES=frame_000000.pgm;frame_000004.pgm;timestamps.txt"
    "-DEXPECT_PGM_HEADER=^P5\n320 240\n255\n" -P ${_probe_script})
  add_test(NAME v4l2_probe_fake_mjpeg COMMAND ${CMAKE_COMMAND}
    -DPROBE=$<TARGET_FILE:rbslam_v4l2_probe>
    "-DARGS=/dev/video9;--fake=mjpeg;--width;160;--height;120;--frames;3;--out;%OUT_DIR%"
    -DOUT_DIR=${_probe_out}/mjpeg -DEXPECT_RC=0 "-DEXPECT_OUT=stream: +MJPEG 160x120"
    "-DEXPECT_FILES=frame_000002.pgm" "-DEXPECT_PGM_HEADER=^P5\n160 120\n255\n"
    -P ${_probe_script})
  add_test(NAME v4l2_probe_fake_unplugged COMMAND ${CMAKE_COMMAND}
    -DPROBE=$<TARGET_FILE:rbslam_v4l2_probe> "-DARGS=/dev/video9;--fake;--fake-unplug-at;2;--frames;5"
    -DEXPECT_RC=5 "-DEXPECT_OUT=capture failed after 2 frames: VIDIOC_DQBUF: device disconnected \\(ENODEV\\)"
    -P ${_probe_script})
  add_test(NAME v4l2_probe_fake_no_usable_format COMMAND ${CMAKE_COMMAND}
    -DPROBE=$<TARGET_FILE:rbslam_v4l2_probe> "-DARGS=/dev/video9;--fake=h264"
    -DEXPECT_RC=4 "-DEXPECT_OUT=cannot stream: no usable format.*offered: H264\\) \\[NOT_FOUND\\]"
    -P ${_probe_script})
endif()
