#include <gtest/gtest.h>

#include <stdexcept>

#include "tracking/fiducial_pattern.h"

using namespace stickies;

TEST(FiducialPattern, ComplementAndHalfLit) {
  const FiducialLayout layout;
  int litF = 0, total = 0;
  for (int y = 0; y < 300; ++y)
    for (int x = 0; x < 300; ++x) {
      const double s = (x + 0.5) / 300, t = (y + 0.5) / 300;
      const bool f = layout.lit(s, t, Polarity::kF), nf = layout.lit(s, t, Polarity::kNotF);
      ASSERT_NE(f, nf);  // inside the quad, ~F is exactly the complement of F
      litF += f;
      ++total;
    }
  EXPECT_NEAR(static_cast<double>(litF) / total, 0.5, 0.01);
  EXPECT_FALSE(layout.lit(-0.01, 0.5, Polarity::kF));
  EXPECT_FALSE(layout.lit(-0.01, 0.5, Polarity::kNotF));
  EXPECT_TRUE(layout.lit(0.05, 0.05, Polarity::kF));  // cell (0,0) lit in F
}

TEST(FiducialPattern, RenderedIntoProjectorQuad) {
  const FiducialLayout layout;
  cv::Mat img = cv::Mat::zeros(768, 1024, CV_8UC1);
  layout.renderInto(img, rectQuad(100, 100, 600, 600), Polarity::kF);
  EXPECT_EQ(img.at<uint8_t>(110, 110), 255);  // inside cell (0,0)
  EXPECT_EQ(img.at<uint8_t>(110, 250), 0);    // cell (1,0)
  EXPECT_EQ(img.at<uint8_t>(50, 50), 0);      // outside
  EXPECT_NEAR(cv::countNonZero(img) / (600.0 * 600.0), 0.5, 0.01);
}

TEST(FiducialPattern, TemplateValuesAndBadLayouts) {
  const FiducialLayout layout;
  const cv::Mat t = layout.makeTemplate(48, Polarity::kF, 2.5f, 1.0f, 0.0);
  EXPECT_FLOAT_EQ(t.at<float>(2, 2), 2.5f);
  EXPECT_FLOAT_EQ(t.at<float>(2, 20), 1.0f);
  EXPECT_THROW(FiducialLayout({0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(FiducialLayout({0.0, 0.5, 0.5, 1.0}), std::invalid_argument);
}
