#pragma once
// Paper scenes shaped for tests.
#include "sim/paper_scenes.h"

namespace unveil {

/// Paper scene 1 with `points` OOI samples and its obstacles removed.
inline PaperScene SceneWithoutObstacles(int points) {
  PaperScene scene = GeneratePaperScene(1, points);
  scene.obstacle_centers_W.clear();
  return scene;
}

}  // namespace unveil
