/* Synthetic data for the C example and the C-interface tests (tests/c_api): a seeded generator,
 * a two-view scene with known motion, and a 2-D room with a ray caster. C99, no heap. */
#ifndef RBSLAM_EXAMPLES_C_API_SCENES_H_
#define RBSLAM_EXAMPLES_C_API_SCENES_H_

#include <stdint.h>

#include "rbslam/c/rbslam.h"

/* Uniform in [0, 1) from a 64-bit LCG (Knuth's MMIX constants). */
float scene_uniform(uint64_t* state);

/* Rotation matrix (row-major) R = Rz(yaw) Ry(pitch) Rx(roll) [rad]. */
void scene_rotation(float roll, float pitch, float yaw, float R[9]);

/* Angle of R_a^T R_b [rad] (both row-major rotation matrices). */
float scene_rotation_error(const float Ra[9], const float Rb[9]);

/* Angle between two 3-vectors [rad]. */
float scene_angle(const float a[3], const float b[3]);

/* N points X1 in camera 1 (x in [-2, 2], y in [-1.5, 1.5], z in [3, 8] m), X2 = R^T (X1 - t);
 * q1 = X1, q2 = X2 (as bearings, not normalised). The first `outliers` points get a random q2.
 * Also the pixels of both (fx = fy = 300, cx = 160, cy = 120, no distortion). */
typedef struct two_view_scene {
  int count;
  float R[9];      /* camera1_R_camera2, row-major */
  float t[3];      /* camera1_t_camera2 [m] */
  float q1[64 * 3];
  float q2[64 * 3];
  float uv1[64 * 2];
  float uv2[64 * 2];
} two_view_scene;
void scene_two_view(int count, int outliers, uint64_t seed, two_view_scene* scene);
/* The camera the pixels are for. */
rbslam_camera scene_camera(void);

/* A 5 m x 4 m room with an off-centre box and a pillar. range_max: no hit within it. */
float scene_room_cast(float x, float y, float angle, float range_max);
/* A scan of `beams` beams from -90 deg at 2 deg steps (91 beams cover 180 deg) at pose. */
void scene_room_scan(const rbslam_pose2* pose, int beams, float range_max, float* ranges);
/* Compose a (x) b: b expressed in a's frame. */
rbslam_pose2 scene_compose(const rbslam_pose2* a, const rbslam_pose2* b);

#endif /* RBSLAM_EXAMPLES_C_API_SCENES_H_ */
