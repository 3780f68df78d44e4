// This file is part of the stereo_uncertainty module, an OpenCV contrib-style module.
// It is subject to the license terms in the LICENSE file found in the top-level directory.
#include "test_precomp.hpp"

#if defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define SU_TEST_UNDER_TSAN 1
#endif
#endif

#ifdef SU_TEST_UNDER_TSAN
#include <atomic>
#include <thread>
#include <vector>

#include "opencv2/core/parallel/parallel_backend.hpp"

namespace {
/** cv::parallel_for_ on std::thread, for the ThreadSanitizer build (test/sanitizers.sh tsan). Debian's OpenCV
runs parallel_for_ on TBB, which is not instrumented: TSan does not see the synchronization at the end of a
parallel region and reports every result a worker wrote and the caller reads as a race (false positives in
our code, so no suppression could tell them from real ones). With this backend the workers are started and
joined through pthread_create / pthread_join, which TSan intercepts: it sees the region's start and end, and
reports exactly the races inside a region: workers that touch the same memory without synchronization. */
class StdThreadParallelFor CV_FINAL : public cv::parallel::ParallelForAPI
{
public:
    void parallel_for(int tasks, FN_parallel_for_body_cb_t body, void* data) CV_OVERRIDE
    {
        std::atomic<int> next(0);
        auto work = [&](int index) {
            threadIndex() = index;
            for (int t; (t = next.fetch_add(1)) < tasks;)
                body(t, t + 1, data);
            threadIndex() = 0;
        };
        std::vector<std::thread> workers;
        for (int i = 1; i < std::min(numThreads_, tasks); ++i)
            workers.emplace_back(work, i);
        work(0);
        for (std::thread& w : workers)
            w.join();
    }
    int getThreadNum() const CV_OVERRIDE { return threadIndex(); }
    int getNumThreads() const CV_OVERRIDE { return numThreads_; }
    int setNumThreads(int n) CV_OVERRIDE
    {
        const int old = numThreads_;
        numThreads_ = n > 0 ? n : 4;
        return old;
    }
    const char* getName() const CV_OVERRIDE { return "su_tsan_std_thread"; }

private:
    static int& threadIndex()
    {
        static thread_local int index = 0;
        return index;
    }
    int numThreads_ = 4;
};
}  // namespace
#endif

#ifdef STEREO_UNCERTAINTY_STANDALONE
int main(int argc, char** argv)
{
#ifdef SU_TEST_UNDER_TSAN
    cv::parallel::setParallelForBackend(std::make_shared<StdThreadParallelFor>());
#endif
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
#else
CV_TEST_MAIN("")
#endif
