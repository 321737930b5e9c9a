/*
 * What port/opencv's two C++ files share (not installed, not for C).
 */
#ifndef TRAVLEARN_CV_INTERNAL_HPP
#define TRAVLEARN_CV_INTERNAL_HPP

#include <opencv2/core.hpp>

#include "travlearn/image.h"

namespace tl_cv {

/* A cv::Mat header over a tl_img_t (no copy): 1 or 3 channels of 8 or 16
 * bits, the stride at least a row. TL_OK or a negative code with msg
 * (which may be NULL). */
int img_to_mat(const tl_img_t *img, cv::Mat *m, char *msg, size_t msg_len);

} /* namespace tl_cv */

#endif /* TRAVLEARN_CV_INTERNAL_HPP */
