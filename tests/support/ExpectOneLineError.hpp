// A test helper for bad-input cases: the call must throw std::invalid_argument with a one-line
// message that holds every needle (a file, line, JSON path or value the user has to see).
#pragma once

#include <gtest/gtest.h>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace semshade::test {

template <typename F> void expectOneLineError(F&& what, std::initializer_list<std::string> needles) {
    try {
        what();
        ADD_FAILURE() << "no error; expected one naming " << *needles.begin();
    } catch (const std::invalid_argument& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
        for (const std::string& n : needles)
            EXPECT_NE(msg.find(n), std::string::npos) << "'" << n << "' not in: " << msg;
    }
}

} // namespace semshade::test
