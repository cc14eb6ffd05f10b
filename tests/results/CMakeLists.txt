#results / : the database(schema, transactions, a killed process), its background writer, the
#recorder.
adea_add_test(test_results LABELS results unit LIBS adea_results SOURCES results_db_test.cpp)
