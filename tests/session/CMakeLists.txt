# test_session
