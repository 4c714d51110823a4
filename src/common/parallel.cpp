#include "common/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace proxycook {

unsigned resolveJobs(int jobs) {
    if (jobs > 0) return static_cast<unsigned>(jobs);
    return std::max(1u, std::thread::hardware_concurrency());
}

void parallelFor(size_t count, unsigned jobs, const std::function<void(size_t)>& task) {
    const size_t threads_wanted = std::min<size_t>(std::max(jobs, 1u), count);
    if (threads_wanted <= 1) {
        for (size_t i = 0; i < count; ++i)
            task(i);
        return;
    }
    std::atomic<size_t> next{0};
    std::atomic<bool> failed{false};
    std::exception_ptr first_error;
    std::mutex error_mutex;
    auto worker = [&] {
        for (size_t i = next++; i < count && !failed; i = next++) {
            try {
                task(i);
            } catch (...) {
                std::lock_guard<std::mutex> lock(error_mutex);
                if (!first_error) first_error = std::current_exception();
                failed = true;
            }
        }
    };
    std::vector<std::thread> threads;
    threads.reserve(threads_wanted - 1);
    for (size_t t = 1; t < threads_wanted; ++t) {
        try {
            threads.emplace_back(worker);
        } catch (const std::system_error&) {  // no more threads to be had: the ones running do the rest
            break;
        }
    }
    worker();  // the calling thread is one of the workers
    for (std::thread& thread : threads)
        thread.join();
    if (first_error) std::rethrow_exception(first_error);
}

}  // namespace proxycook
