"""Drawing: curve plots now; frame rendering later."""
