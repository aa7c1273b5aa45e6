// lrv_cv_ref.cpp - OpenCV reference implementations; see lrv_cv_ref.h.
#include "cv/lrv_cv_ref.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

extern "C" lrv_status_t lrv_cv_stereobm(const uint8_t *left_rgb, const uint8_t *right_rgb, int width,
                                        int height, int num_disp, int block, uint16_t *disp16)
{
    if (!left_rgb || !right_rgb || !disp16 || width <= 0 || height <= 0) return LRV_ERR_ARG;
    if (num_disp <= 0 || num_disp % 16 != 0 || block < 5 || block > 255 || block % 2 == 0) return LRV_ERR_RANGE;
    try {
        cv::setNumThreads(1);
        cv::Mat l(height, width, CV_8UC3, const_cast<uint8_t *>(left_rgb));
        cv::Mat r(height, width, CV_8UC3, const_cast<uint8_t *>(right_rgb));
        cv::Mat lg, rg, d;
        cv::cvtColor(l, lg, cv::COLOR_RGB2GRAY);
        cv::cvtColor(r, rg, cv::COLOR_RGB2GRAY);
        cv::Ptr<cv::StereoBM> bm = cv::StereoBM::create(num_disp, block);
        bm->compute(lg, rg, d);   // CV_16S, disparity x16, negative = invalid
        for (int y = 0; y < height; y++) {
            const int16_t *row = d.ptr<int16_t>(y);
            for (int x = 0; x < width; x++)
                disp16[(size_t)y * width + x] = row[x] > 0 ? (uint16_t)row[x] : 0;
        }
    } catch (const cv::Exception &) {
        return LRV_ERR_ARG;
    }
    return LRV_OK;
}

extern "C" void lrv_cv_put_text(uint8_t *rgb, int width, int height, int x, int y, double scale, const char *text)
{
    if (!rgb || !text || width <= 0 || height <= 0) return;
    cv::Mat m(height, width, CV_8UC3, rgb);
    int base = 0;
    cv::Size sz = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base);
    cv::rectangle(m, cv::Point(x - 2, y - sz.height - 3), cv::Point(x + sz.width + 2, y + base + 1),
                  cv::Scalar(0, 0, 0), cv::FILLED);
    cv::putText(m, text, cv::Point(x, y), cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 1,
                cv::LINE_AA);
}
