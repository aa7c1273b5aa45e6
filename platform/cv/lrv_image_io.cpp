// lrv_image_io.cpp - OpenCV-backed image I/O; see lrv_image_io.h.
#include "cv/lrv_image_io.h"

#include <cstring>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace {

lrv_status_t write_mat(const char *path, const cv::Mat &m)
{
    try {
        return cv::imwrite(path, m) ? LRV_OK : LRV_ERR_IO;
    } catch (const cv::Exception &) {
        return LRV_ERR_IO;
    }
}

bool dims_ok(int w, int h) { return w > 0 && h > 0 && w <= 65536 && h <= 65536; }

}  // namespace

extern "C" lrv_status_t lrv_png_write_rgb8(const char *path, int width, int height, const uint8_t *rgb)
{
    if (!path || !rgb || !dims_ok(width, height)) return LRV_ERR_ARG;
    cv::Mat in(height, width, CV_8UC3, const_cast<uint8_t *>(rgb)), bgr;
    cv::cvtColor(in, bgr, cv::COLOR_RGB2BGR);
    return write_mat(path, bgr);
}

extern "C" lrv_status_t lrv_png_write_gray8(const char *path, int width, int height, const uint8_t *gray)
{
    if (!path || !gray || !dims_ok(width, height)) return LRV_ERR_ARG;
    return write_mat(path, cv::Mat(height, width, CV_8UC1, const_cast<uint8_t *>(gray)));
}

extern "C" lrv_status_t lrv_png_write_gray16(const char *path, int width, int height, const uint16_t *gray)
{
    if (!path || !gray || !dims_ok(width, height)) return LRV_ERR_ARG;
    return write_mat(path, cv::Mat(height, width, CV_16UC1, const_cast<uint16_t *>(gray)));
}

extern "C" lrv_status_t lrv_image_read_rgb8(const char *path, uint8_t *rgb, size_t cap, int *width, int *height)
{
    if (!path || !rgb || !width || !height) return LRV_ERR_ARG;
    cv::Mat m;
    try {
        m = cv::imread(path, cv::IMREAD_COLOR);
    } catch (const cv::Exception &) {
        return LRV_ERR_IO;
    }
    if (m.empty()) return LRV_ERR_IO;
    if ((size_t)m.cols * m.rows * 3u > cap) return LRV_ERR_SIZE;
    cv::Mat out(m.rows, m.cols, CV_8UC3, rgb);
    cv::cvtColor(m, out, cv::COLOR_BGR2RGB);
    *width = m.cols;
    *height = m.rows;
    return LRV_OK;
}

extern "C" lrv_status_t lrv_image_read_gray16(const char *path, uint16_t *gray, size_t cap, int *width, int *height)
{
    if (!path || !gray || !width || !height) return LRV_ERR_ARG;
    cv::Mat m;
    try {
        m = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
    } catch (const cv::Exception &) {
        return LRV_ERR_IO;
    }
    if (m.empty()) return LRV_ERR_IO;
    if ((size_t)m.cols * m.rows > cap) return LRV_ERR_SIZE;
    cv::Mat out(m.rows, m.cols, CV_16UC1, gray);
    m.convertTo(out, CV_16U);
    *width = m.cols;
    *height = m.rows;
    return LRV_OK;
}
