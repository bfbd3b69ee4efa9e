// rig::TruthAnchor (common/rig/truth_anchor.h): which ARUCO frame's sheet
// points the ground truth measures on, for initialisations, re-acquisitions
// and resumes; rig::litTexels, the sheet points a projector quad lights;
// rig::exposureTruth, the truth measured on them.
#include <gtest/gtest.h>

#include <limits>

#include "rig/camera_model.h"
#include "rig/scene.h"
#include "rig/shown_alignment.h"
#include "rig/truth_anchor.h"

namespace {

using namespace stickies;
using namespace stickies::rig;
using Templates = TruthAnchor::Templates;
using Outcome = TruthAnchor::Outcome;

Quad square(double x, double y, double s = 10.0) {
  return {Vec2(x, y), Vec2(x + s, y), Vec2(x + s, y + s), Vec2(x, y + s)};
}

void expectQuad(const Quad* got, const Quad& want) {
  ASSERT_NE(got, nullptr);
  for (int i = 0; i < 4; ++i) EXPECT_EQ((*got)[i], want[i]) << "corner " << i;
}

TEST(RigTruthAnchor, NoAnchorBeforeAnInitialisation) {
  TruthAnchor a;
  EXPECT_EQ(a.texels(), nullptr);
  EXPECT_EQ(a.onTemplates(Templates::kInitialisation, 7), Outcome::kNoArucoFrame);
  EXPECT_EQ(a.texels(), nullptr) << "templates with no ARUCO frame recorded leave the truth on the content rectangle";
}

TEST(RigTruthAnchor, AdoptsTheArucoFrameUpToFourBeforeTheTemplates) {
  for (int back = 1; back <= TruthAnchor::kLookBack; ++back) {
    TruthAnchor a;
    a.recordAruco(100, square(10, 20));
    EXPECT_EQ(a.onTemplates(Templates::kInitialisation, 100 + back), Outcome::kAdopted) << back;
    expectQuad(a.texels(), square(10, 20));
  }
  TruthAnchor far;
  far.recordAruco(100, square(10, 20));
  EXPECT_EQ(far.onTemplates(Templates::kInitialisation, 100 + TruthAnchor::kLookBack + 1), Outcome::kNoArucoFrame);
  EXPECT_EQ(far.onTemplates(Templates::kInitialisation, 100), Outcome::kNoArucoFrame)
      << "the ARUCO frame comes before the templates' ARUCO_INV frame, not at it";
  EXPECT_EQ(far.texels(), nullptr);
}

TEST(RigTruthAnchor, ReacquisitionAndResumeKeepTheInitialisationsSheetPoints) {
  TruthAnchor a;
  a.recordAruco(10, square(1, 1));
  ASSERT_EQ(a.onTemplates(Templates::kInitialisation, 11), Outcome::kAdopted);
  // Later ARUCO frames (a re-acquisition shows none, but a failed re-init may
  // have) must not move the anchor of a re-acquisition or a resume.
  a.recordAruco(50, square(300, 300));
  EXPECT_EQ(a.onTemplates(Templates::kReacquisition, 51), Outcome::kKept);
  expectQuad(a.texels(), square(1, 1));
  EXPECT_EQ(a.onTemplates(Templates::kResume, 51), Outcome::kKept);
  expectQuad(a.texels(), square(1, 1));
  // A new initialisation does move it.
  EXPECT_EQ(a.onTemplates(Templates::kInitialisation, 51), Outcome::kAdopted);
  expectQuad(a.texels(), square(300, 300));
}

TEST(RigTruthAnchor, ReacquisitionBeforeAnyInitialisationSetsNoAnchor) {
  TruthAnchor a;
  a.recordAruco(10, square(1, 1));
  EXPECT_EQ(a.onTemplates(Templates::kReacquisition, 11), Outcome::kKept);
  EXPECT_EQ(a.texels(), nullptr);
}

TEST(RigTruthAnchor, SkipsAnUnusableArucoFrameAndKeepsTheOldAnchorWhenNoneIsUsable) {
  TruthAnchor a;
  a.recordAruco(10, square(5, 5));
  a.recordAruco(11, std::nullopt);  // the plane was not visible
  EXPECT_EQ(a.onTemplates(Templates::kInitialisation, 12), Outcome::kAdopted);
  expectQuad(a.texels(), square(5, 5));
  a.recordAruco(20, std::nullopt);
  EXPECT_EQ(a.onTemplates(Templates::kInitialisation, 21), Outcome::kNoArucoFrame);
  expectQuad(a.texels(), square(5, 5));
}

TEST(RigTruthAnchor, HistoryHoldsKHistoryFrames) {
  TruthAnchor a;
  a.recordAruco(5, square(1, 1));
  a.recordAruco(5 + TruthAnchor::kHistory, square(2, 2));  // the same slot
  EXPECT_EQ(a.onTemplates(Templates::kInitialisation, 6), Outcome::kNoArucoFrame)
      << "frame 5 was overwritten: its slot now holds another frame";
  EXPECT_EQ(a.onTemplates(Templates::kInitialisation, 6 + TruthAnchor::kHistory), Outcome::kAdopted);
  expectQuad(a.texels(), square(2, 2));
}

TEST(RigTruthAnchor, TemplatesOfImpossibleFramesFindNothing) {
  TruthAnchor a;
  a.recordAruco(0, square(1, 1));
  for (int64_t seq : {int64_t{0}, int64_t{-1}, int64_t{-3}, std::numeric_limits<int64_t>::min()})
    EXPECT_EQ(a.onTemplates(Templates::kInitialisation, seq), Outcome::kNoArucoFrame) << seq;
  EXPECT_EQ(a.onTemplates(Templates::kInitialisation, 1), Outcome::kAdopted);
}

Scene flatScene() {
  return Scene(TexturedPlane(cv::Mat(640, 800, CV_32FC1, cv::Scalar(1.0)), 200.0),
               RigidTransform{Mat3::Identity(), Vec3(0, 0, 600)}, defaultCamera(), defaultProjector());
}

TEST(RigTruthAnchor, LitTexelsAreWhereTheQuadsLightLandsOnTheSheet) {
  const Scene scene = flatScene();
  const FrameGeometry g = scene.at(0.0);
  const Quad rect = square(400, 300, 200);
  const std::optional<Quad> texels = litTexels(g, rect);
  ASSERT_TRUE(texels);
  const std::optional<Quad> cam = projectorToCamera(g, rect);
  ASSERT_TRUE(cam);
  // The truth of those sheet points is where the quad's corners were seen:
  // texel -> camera inverts camera -> texel (1e-6 px: double round trip).
  const SurfaceTruth truth = trueSurfaceCorners(g, &*texels);
  ASSERT_TRUE(truth.valid);
  for (int i = 0; i < 4; ++i) EXPECT_LT((truth.corners[i] - (*cam)[i]).norm(), 1e-6) << "corner " << i;
}

TEST(RigTruthAnchor, LitTexelsNeedTheVisiblePlane) {
  const Scene scene = flatScene();
  FrameGeometry g = scene.at(0.0);
  g.homographies.plane_visible = false;
  EXPECT_FALSE(litTexels(g, square(400, 300, 200)));
}

TEST(RigTruthAnchor, ExposureTruthMeasuresTheShownFiducialOnTheAnchorsSheetPoints) {
  const Scene scene = flatScene();
  const FrameGeometry g = scene.at(0.0);
  const Quad rect = square(400, 300, 200);
  const std::optional<Quad> anchor = litTexels(g, rect);
  ASSERT_TRUE(anchor);
  ShownState st;
  st.mode = ProjectorMode::kTrack;
  st.fiducial = rect;  // drawn exactly on the anchor's sheet points
  ExposureTruth e = exposureTruth(g, st, &*anchor);
  ASSERT_TRUE(e.surface.valid);
  ASSERT_TRUE(e.fiducial);
  EXPECT_LT(e.alignment_rms_px, 1e-6);
  st.fiducial = square(410, 300, 200);  // 10 projector px to the right
  e = exposureTruth(g, st, &*anchor);
  ASSERT_TRUE(e.fiducial);
  EXPECT_DOUBLE_EQ(e.alignment_rms_px, cornerRms(*e.fiducial, e.surface.corners));
  EXPECT_GT(e.alignment_rms_px, 1.0);
  // Content hidden: the fiducial is still shown and measured; the viewer's
  // alignment (content shown) is not.
  st.content_hidden = true;
  EXPECT_DOUBLE_EQ(exposureTruth(g, st, &*anchor).alignment_rms_px, e.alignment_rms_px);
  EXPECT_EQ(trueAlignmentPx(g, st, &*anchor), -1.0);
  // INIT shows no fiducial: the surface truth alone.
  st.mode = ProjectorMode::kInit;
  e = exposureTruth(g, st, &*anchor);
  EXPECT_TRUE(e.surface.valid);
  EXPECT_FALSE(e.fiducial);
  EXPECT_EQ(e.alignment_rms_px, -1.0);
}

}  // namespace
