/* lrv_bench_table.c - the rows of lrv-bench, one line each: name, what one
 * run does, payload bytes per run, setup, teardown, {lrv}, {reference},
 * check.  Later rows (stereo vs cv::StereoBM, blur vs cv::GaussianBlur, ...)
 * add a line here and their functions to lrv_bench.h. */
#include "bench/lrv_bench.h"
#include "bench/lrv_bench_convfeat.h"
#include "bench/lrv_bench_gauss.h"
#include "bench/lrv_bench_stereo.h"
#include "log/lrv_log.h"

#define STEREO_PAYLOAD (LRV_STEREO_HEAD + 2u * 512u * 384u * 3u)

const lrv_bench_entry_t lrv_bench_table[] = {
    { "crc32 4 MiB", "CRC-32 of 4 MiB", LRV_BENCH_CRC_BYTES,
      lrv_bench_crc_setup, lrv_bench_crc_teardown,
      { "k_crc32_u8", lrv_bench_crc_lrv }, { "zlib crc32()", lrv_bench_crc_zlib },
      lrv_bench_crc_check },
    { "log write 512x384 stereo", "write one stereo record", STEREO_PAYLOAD,
      lrv_bench_log_write_setup, lrv_bench_log_write_teardown,
      { "lrv_log_write_stereo", lrv_bench_log_write_lrv }, { "ZSTD_compress2", lrv_bench_log_write_zstd },
      lrv_bench_log_write_check },
    { "log read 512x384 stereo", "read one stereo record", STEREO_PAYLOAD,
      lrv_bench_log_read_setup, lrv_bench_log_read_teardown,
      { "lrv_log_next+decode", lrv_bench_log_read_lrv }, { "ZSTD_decompressDCtx", lrv_bench_log_read_zstd },
      lrv_bench_log_read_check },
    { "sim stereo frame 512x384", "render both eyes with ground truth, drive 0.5 s", 0,
      lrv_bench_sim_setup, lrv_bench_sim_teardown,
      { "lrv-sim (OSMesa)", lrv_bench_sim_lrv }, { NULL, NULL },
      lrv_bench_sim_check },
    { "stereo 512x384x64", "disparity of one grey pair, block 9", 2u * 512u * 384u,
      lrv_bench_stereo_512_setup, lrv_bench_stereo_teardown,
      { "k_sad_stereo_u8", lrv_bench_stereo_lrv }, { "cv::StereoBM", lrv_bench_stereo_bm },
      lrv_bench_stereo_check },
    { "stereo 160x120x32", "disparity of one grey pair, block 9", 2u * 160u * 120u,
      lrv_bench_stereo_160_setup, lrv_bench_stereo_teardown,
      { "k_sad_stereo_u8", lrv_bench_stereo_lrv }, { "cv::StereoBM", lrv_bench_stereo_bm },
      lrv_bench_stereo_check },
    { "gauss blur 512x384 7 taps", "blur one grey 512x384 image", LRV_BENCH_GAUSS_BYTES,
      lrv_bench_gauss7_setup, lrv_bench_gauss_teardown,
      { "k_gauss_sep_u8", lrv_bench_gauss_lrv }, { "cv::GaussianBlur", lrv_bench_gauss_cv },
      lrv_bench_gauss_check },
    { "gauss blur 512x384 25 taps", "blur one grey 512x384 image", LRV_BENCH_GAUSS_BYTES,
      lrv_bench_gauss25_setup, lrv_bench_gauss_teardown,
      { "k_gauss_sep_u8", lrv_bench_gauss_lrv }, { "cv::GaussianBlur", lrv_bench_gauss_cv },
      lrv_bench_gauss_check },
    { "conv features pyramid row", "features of every window of one pyramid row", 0,
      lrv_bench_convfeat_setup, lrv_bench_convfeat_teardown,
      { "k_convfeat_s16", lrv_bench_convfeat_lrv }, { "k_convfeat_s16_ref (float)", lrv_bench_convfeat_ref },
      lrv_bench_convfeat_check },
    { "rbf features pyramid row", "features of every window of one pyramid row", 0,
      lrv_bench_convfeat_setup, lrv_bench_convfeat_teardown,
      { "k_rbf_u8", lrv_bench_rbf_lrv }, { "k_rbf_u8_ref (float exp)", lrv_bench_rbf_ref },
      lrv_bench_rbf_check },
};

const size_t lrv_bench_table_count = sizeof lrv_bench_table / sizeof lrv_bench_table[0];
