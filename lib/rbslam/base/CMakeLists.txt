rbslam_add_module(base SOURCES
  assert.cc
  assert.h
  object_pool.h
  random.cc
  random.h
  resampling.cc
  resampling.h
  ring_buffer.h
  shared_pool.cc
  shared_pool.h
  span.h
  static_vector.h
  status.cc
  status.h
  trajectory_tree.cc
  trajectory_tree.h
)
# Random draws and resampling give the same bits on every target: no fused multiply-add.
# random.cc and resampling.cc rely on -ffp-contract=off, which rbslam_strict sets for every target.
