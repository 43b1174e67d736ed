/* Synthetic data for the C example and the C-interface tests (see scenes.h). */
#include "scenes.h"

#include <math.h>

float scene_uniform(uint64_t* state) {
  *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
  return (float)(*state >> 40) / 16777216.0f;
}

void scene_rotation(float roll, float pitch, float yaw, float R[9]) {
  const float cr = cosf(roll), sr = sinf(roll);
  const float cp = cosf(pitch), sp = sinf(pitch);
  const float cy = cosf(yaw), sy = sinf(yaw);
  R[0] = cy * cp;
  R[1] = cy * sp * sr - sy * cr;
  R[2] = cy * sp * cr + sy * sr;
  R[3] = sy * cp;
  R[4] = sy * sp * sr + cy * cr;
  R[5] = sy * sp * cr - cy * sr;
  R[6] = -sp;
  R[7] = cp * sr;
  R[8] = cp * cr;
}

float scene_rotation_error(const float Ra[9], const float Rb[9]) {
  /* trace(Ra^T Rb) = sum of the elementwise products. */
  float tr = 0.0f;
  int i;
  float c;
  for (i = 0; i < 9; ++i) tr += Ra[i] * Rb[i];
  c = 0.5f * (tr - 1.0f);
  if (c > 1.0f) c = 1.0f;
  if (c < -1.0f) c = -1.0f;
  return acosf(c);
}

float scene_angle(const float a[3], const float b[3]) {
  const float dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const float na = sqrtf(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  const float nb = sqrtf(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
  float c = dot / (na * nb);
  if (c > 1.0f) c = 1.0f;
  if (c < -1.0f) c = -1.0f;
  return acosf(c);
}

rbslam_camera scene_camera(void) {
  rbslam_camera c;
  c.fx = 300.0f;
  c.fy = 300.0f;
  c.cx = 160.0f;
  c.cy = 120.0f;
  c.width = 320;
  c.height = 240;
  c.k1 = c.k2 = c.p1 = c.p2 = c.k3 = 0.0f;
  return c;
}

void scene_two_view(int count, int outliers, uint64_t seed, two_view_scene* s) {
  uint64_t rng = seed;
  const rbslam_camera cam = scene_camera();
  int i;
  s->count = count;
  scene_rotation(0.02f, -0.03f, 0.05f, s->R); /* ~1.1, -1.7, 2.9 deg */
  s->t[0] = 0.4f;
  s->t[1] = 0.05f;
  s->t[2] = 0.1f;
  for (i = 0; i < count; ++i) {
    float X1[3], d[3], X2[3];
    int r;
    X1[0] = -2.0f + 4.0f * scene_uniform(&rng);
    X1[1] = -1.5f + 3.0f * scene_uniform(&rng);
    X1[2] = 3.0f + 5.0f * scene_uniform(&rng);
    for (r = 0; r < 3; ++r) d[r] = X1[r] - s->t[r];
    for (r = 0; r < 3; ++r) X2[r] = s->R[r] * d[0] + s->R[3 + r] * d[1] + s->R[6 + r] * d[2];
    if (i < outliers) { /* a random direction in front of camera 2 */
      X2[0] = -0.5f + scene_uniform(&rng);
      X2[1] = -0.5f + scene_uniform(&rng);
      X2[2] = 1.0f;
    }
    for (r = 0; r < 3; ++r) {
      s->q1[3 * i + r] = X1[r];
      s->q2[3 * i + r] = X2[r];
    }
    s->uv1[2 * i] = cam.fx * X1[0] / X1[2] + cam.cx;
    s->uv1[2 * i + 1] = cam.fy * X1[1] / X1[2] + cam.cy;
    s->uv2[2 * i] = cam.fx * X2[0] / X2[2] + cam.cx;
    s->uv2[2 * i + 1] = cam.fy * X2[1] / X2[2] + cam.cy;
  }
}

typedef struct segment {
  float ax, ay, bx, by;
} segment;

static const segment kRoom[] = {
    /* walls */
    {0.0f, 0.0f, 5.0f, 0.0f}, {5.0f, 0.0f, 5.0f, 4.0f}, {5.0f, 4.0f, 0.0f, 4.0f},
    {0.0f, 4.0f, 0.0f, 0.0f},
    /* box */
    {3.2f, 2.6f, 3.8f, 2.6f}, {3.8f, 2.6f, 3.8f, 3.1f}, {3.8f, 3.1f, 3.2f, 3.1f},
    {3.2f, 3.1f, 3.2f, 2.6f},
    /* pillar */
    {1.0f, 0.8f, 1.3f, 0.8f}, {1.3f, 0.8f, 1.3f, 1.1f}, {1.3f, 1.1f, 1.0f, 1.1f},
    {1.0f, 1.1f, 1.0f, 0.8f},
    /* a wall stub */
    {0.0f, 2.0f, 0.7f, 2.0f},
};

float scene_room_cast(float px, float py, float a, float range_max) {
  const float dx = cosf(a);
  const float dy = sinf(a);
  float best = range_max;
  size_t i;
  for (i = 0; i < sizeof kRoom / sizeof kRoom[0]; ++i) {
    const segment* s = &kRoom[i];
    const float ex = s->bx - s->ax;
    const float ey = s->by - s->ay;
    const float den = dx * ey - dy * ex;
    float wx, wy, t, u;
    if (fabsf(den) < 1e-9f) continue;
    wx = s->ax - px;
    wy = s->ay - py;
    t = (wx * ey - wy * ex) / den;
    u = (wx * dy - wy * dx) / den;
    if (t > 0.0f && u >= 0.0f && u <= 1.0f && t < best) best = t;
  }
  return best;
}

void scene_room_scan(const rbslam_pose2* pose, int beams, float range_max, float* ranges) {
  int i;
  for (i = 0; i < beams; ++i) {
    const float a = pose->theta - 1.5707963f + (float)i * 0.034906585f;
    ranges[i] = scene_room_cast(pose->x, pose->y, a, range_max);
  }
}

rbslam_pose2 scene_compose(const rbslam_pose2* a, const rbslam_pose2* b) {
  rbslam_pose2 r;
  const float c = cosf(a->theta), s = sinf(a->theta);
  r.x = a->x + c * b->x - s * b->y;
  r.y = a->y + s * b->x + c * b->y;
  r.theta = a->theta + b->theta;
  return r;
}
