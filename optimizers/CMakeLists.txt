# optimizers: the algorithms; depend on core only. (Filled by the optimizer-framework issue.)
