#pragma once
// Sphere scenes (the paper study's) shaped for tests.
#include "sim/sphere_scenes.h"

namespace unveil {

/// Sphere scene 1 with `points` OOI samples and its obstacles removed.
inline SphereScene SceneWithoutObstacles(int points) {
  SphereScene scene = GenerateSphereScene(1, points);
  scene.obstacle_centers_W.clear();
  return scene;
}

}  // namespace unveil
